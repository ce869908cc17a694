#!/usr/bin/env python3
"""Writes the committed seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/).

Run once after changing a seed here; libFuzzer grows the corpus further in a scratch directory
(tests/fuzz/run.sh never writes into the committed one except through `--merge`). Seeds are named
seed_<what>; crash reproducers are added as regress_<what> by hand (see README in corpus/).
"""
import json
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")

PAPER_2 = "START -> A (1.00)\nA -> a b (0.70) | a A b (0.30)\n"
PAPER_4 = """# the paper's grammar (4), tic-tac-toe
START -> MOVE (1.00)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
"""
TICTACTOE = """@name tictactoe
@start START
START -> MOVE (1.00)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47)
    | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
@terminal pick_near keywords=stone
@terminal pick_far primitive=pick_far keywords=stone
@terminal place_left keywords=field
@terminal place_right keywords=field
"""
SMALL = """@name fuzz-small
@start START
START -> MOVE (1.00)
MOVE -> a TO (0.40) | b TO (0.30) | c (0.30)
TO -> a (0.50) | b c (0.25) | MOVE (0.25)
@terminal a keywords=stone
@terminal b keywords=field
"""
UNICODE = "START → A (1.00)\nA → a (0.5) | a A (0.5)  # left and right recursion\n"
LEFT_RECURSIVE = "@start E\nE -> E plus T (0.3) | T (0.7)\nT -> T times F (0.2) | F (0.8)\nF -> x (0.6) | open E close (0.4)\n"
UNARY_CYCLE = "S -> A (0.5) | s (0.5)\nA -> S (0.9) | a (0.1)\n"
MULTI_START = "@start A B\nA -> a (1.0)\nB -> b B (0.25) | b (0.75)\n"
BROKEN = [
    "START -> MOVE (1.5)\nMOVE -> x (nan)\n",
    "START -> (1.0)\n",
    "START -> A B\n",
    "-> a (1.0)\n",
    "START -> A (1.00)\nA -> A (1.00)\n",  # derives no finite sentence
    "@start NOPE\nS -> s (1.0)\n",
    "S -> s (0.4) | t (0.4)\n",  # does not sum to 1
    "@terminal a keywords=\nS -> a (1.0)\n",
    "S -> s (1.0)\n| t (0.0)\n",
    "S -> s (1e-320) | t (1.0)\n",
]
NOTATION = {"paper_2": PAPER_2, "paper_4": PAPER_4, "tictactoe": TICTACTOE, "small": SMALL,
            "unicode_arrow": UNICODE, "left_recursive": LEFT_RECURSIVE, "unary_cycle": UNARY_CYCLE,
            "multi_start": MULTI_START}

NLTK = {
    "john": "S -> NP VP [1.0]\nNP -> Det N [0.5] | 'John' [0.5]\nVP -> V NP [1.0]\nDet -> 'the' [0.8] | 'a' [0.2]\nN -> 'man' [0.5] | 'telescope' [0.5]\nV -> 'saw' [1.0]\n",
    "start": "%start VP\nVP -> V [0.3] | V NP [0.7]\nV -> \"ate\" [1.0]\nNP -> 'cake' [1.0]\n",
    "tictactoe": "START -> MOVE [1.0]\nMOVE -> 'pick_near' TO [0.4] | 'pick_far' TO [0.6]\nTO -> LEFT 'home' [0.47] | RIGHT 'home' [0.53]\nLEFT -> 'close' 'place_left' 'open' [1.0]\nRIGHT -> 'close' 'place_right' 'open' [1.0]\n",
    "comment": "# a comment\nS -> 'a' S [0.25] | 'a' [0.75]\n",
    "broken_quote": "S -> 'a [1.0]\n",
    "broken_prob": "S -> 'a' [2.0] | 'b' [x]\n",
    "bare_undefined": "S -> A [1.0]\n",
}

GRAMMAR_JSON = {
    "api_example": {"name": "tictactoe", "start": ["START"],
                    "rules": [{"lhs": "START", "rhs": ["MOVE"], "p": 1.0},
                              {"lhs": "MOVE", "rhs": ["pick_near", "TO"], "p": 0.4},
                              {"lhs": "MOVE", "rhs": ["pick_far", "TO"], "p": 0.6},
                              {"lhs": "TO", "rhs": ["home"], "p": 1.0}],
                    "terminals": {"pick_near": {"primitive": "pick_near", "keywords": ["stone"]}}},
    "anbn": {"name": "anbn", "start": ["START"],
             "rules": [{"lhs": "START", "rhs": ["A"], "p": 1.0},
                       {"lhs": "A", "rhs": ["a", "b"], "p": 0.7},
                       {"lhs": "A", "rhs": ["a", "A", "b"], "p": 0.3}]},
    "no_start": {"rules": [{"lhs": "S", "rhs": ["s"], "p": 1.0}]},
    "bad_types": {"name": 3, "start": "S", "rules": [{"lhs": "S", "rhs": "s", "p": "1"}]},
    "negative": {"start": ["S"], "rules": [{"lhs": "S", "rhs": ["s"], "p": -1.0}, {"lhs": "S", "rhs": ["t"], "p": 2.0}]},
    "empty_rhs": {"start": ["S"], "rules": [{"lhs": "S", "rhs": [], "p": 1.0}]},
    "with_id": {"id": "abc", "start": ["S"], "rules": [{"lhs": "S", "rhs": ["s"], "p": 1.0}],
                "terminals": {"s": {"keywords": ["k", "k"]}}},
}


def diag(n, v):
    return [[v if i == j else 0.0 for j in range(n)] for i in range(n)]


def promp(n, dims, mean_value, var, noise=1e-6, overlap=0.7):
    return {"type": "promp", "basis": {"n": n, "overlap": overlap},
            "mean": [mean_value + 0.1 * i for i in range(n * dims)], "cov": diag(n * dims, var), "noise": noise}


LIBRARY_JSON = {
    "one": {"name": "one", "dims": ["x"], "primitives": {"a": promp(2, 1, 0.0, 0.1)}},
    "two": {"name": "two", "dims": ["x", "y"],
            "primitives": {"a": promp(3, 2, 0.0, 0.01), "b": promp(3, 2, 1.0, 0.02, noise=[1e-6, 1e-4])}},
    "tictactoe_dims": {"name": "ttt", "dims": ["x", "y", "z", "gripper"],
                       "primitives": {"home": promp(2, 4, 0.3, 0.01)}},
    "not_psd": {"dims": ["x"], "primitives": {"a": {"type": "promp", "basis": {"n": 2}, "mean": [0, 0],
                                                    "cov": [[1, 2], [2, 1]], "noise": 1e-6}}},
    "wrong_sizes": {"dims": ["x", "y"], "primitives": {"a": {"type": "promp", "basis": {"n": 2}, "mean": [0],
                                                             "cov": [[1]], "noise": 0}}},
    "dup_dims": {"dims": ["x", "x"], "primitives": {}},
    "dmp_guess": {"dims": ["x"], "primitives": {"d": {"type": "dmp"}}},
}

DEMOS = {
    "two_demos": {"dims": ["x", "y"], "basis": {"n": 5},
                  "demonstrations": [
                      {"time": [0.0, 0.25, 0.5, 0.75, 1.0], "points": [[0, 0], [0.1, 0.2], [0.2, 0.3], [0.3, 0.35], [0.4, 0.4]]},
                      {"points": [[0, 0.1], [0.15, 0.25], [0.25, 0.3], [0.4, 0.45]]}]},
    "one_demo": {"dims": ["x"], "basis": {"n": 3}, "demonstrations": [{"points": [[0], [1], [0.5]]}]},
    "type_dmp": {"type": "dmp", "dims": ["x"], "basis": {"n": 4},
                 "demonstrations": [{"points": [[0], [0.3], [0.8], [1.0]]}, {"points": [[0.1], [0.5], [1.1]]}]},
    "bad_time": {"dims": ["x"], "demonstrations": [{"time": [0, 0, 1], "points": [[0], [1], [2]]}]},
    "mismatch": {"dims": ["x", "y"], "demonstrations": [{"points": [[0], [1]]}]},
}


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "seed_" + name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("utf-8"))


def main():
    for name, text in NOTATION.items():
        write("fuzz_grammar_notation", name, text)
    for i, text in enumerate(BROKEN):
        write("fuzz_grammar_notation", "broken_%d" % i, text)
    for name, text in NLTK.items():
        write("fuzz_nltk_import", name, text)
    for name, doc in GRAMMAR_JSON.items():
        write("fuzz_grammar_json", name, json.dumps(doc))
    write("fuzz_grammar_json", "deep", "[" * 200 + "]" * 200)
    write("fuzz_grammar_json", "nan", '{"start": ["S"], "rules": [{"lhs": "S", "rhs": ["s"], "p": NaN}]}')
    for name, doc in LIBRARY_JSON.items():
        write("fuzz_library_json", name, json.dumps(doc))
    write("fuzz_library_json", "huge_exponent", '{"dims": ["x"], "primitives": {"a": {"type": "promp", "basis": {"n": 1}, "mean": [1e400], "cov": [[1]], "noise": 1e-6}}}')
    for name, doc in DEMOS.items():
        # First byte: the query selector of fuzz_demonstrations_json (0: none; 5: type=promp, n).
        for selector in (0, 5, 3):
            write("fuzz_demonstrations_json", "%s_%d" % (name, selector), bytes([selector]) + json.dumps(doc).encode())
    # Evaluation: the grammar text, a NUL byte, then the scene bytes.
    rng = random.Random(7)
    for name in ("small", "paper_2", "left_recursive", "unary_cycle", "multi_start"):
        for i in range(3):
            tail = bytes(rng.randrange(256) for _ in range(160))
            write("fuzz_evaluation", "%s_%d" % (name, i), NOTATION[name].encode() + b"\0" + tail)
    # Sequence requests against the catalog of fuzz_sequence_request ("small" grammar and library).
    base = {"grammar": "small", "library": "small", "transition": {"x": 0.0, "y": 0.0, "gripper": 1.0},
            "viapoints": [],
            "targets": {"stone": [{"point": {"x": 0.2, "y": 0.0}, "label": "0"}],
                        "field": [{"point": {"x": 1.0, "y": 0.2}, "label": "4"}]},
            "mode": "sample", "n": 1, "k": 1, "seed": 7,
            "options": {"k_sigma": 2.0, "metric": "per_dimension", "max_depth": 16, "max_evaluations": 2000,
                        "deadline_ms": 100, "trajectory_samples": 5}}
    seeds = {"by_name": base}
    for mode in ("most_probable", "top_k"):
        seeds["mode_" + mode] = dict(base, mode=mode, k=3)
    seeds["inline_text_grammar"] = dict(base, grammar=SMALL)
    seeds["inline_json_grammar"] = dict(base, grammar={"name": "g", "start": ["S"],
                                                       "rules": [{"lhs": "S", "rhs": ["a", "b"], "p": 1.0}],
                                                       "terminals": {"a": {"keywords": ["stone"]}}})
    seeds["viapoint_mahalanobis"] = dict(base, viapoints=[{"point": {"x": 0.5}, "label": "v"}],
                                         options=dict(base["options"], metric="mahalanobis"))
    seeds["bad_fields"] = dict(base, transition={"x": "nan"}, mode="all")
    seeds["unknown_grammar"] = dict(base, grammar="nope")
    seeds["start_symbol"] = dict(base, targets={"stone": []}, start="MOVE")
    for name, doc in seeds.items():
        write("fuzz_sequence_request", name, json.dumps(doc))
    write("fuzz_sequence_request", "not_json", '{"grammar": ')


if __name__ == "__main__":
    main()
