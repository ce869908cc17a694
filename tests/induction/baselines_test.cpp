// The baselines grammar induction is compared with (issue 17): memorising the demonstrations, a
// bigram model, and SEQUITUR. Each must build, validate without findings, and learn what it claims.
#include <map>

#include "engine/core/random.hpp"
#include "engine/grammar/validation.hpp"
#include "engine/induction/baselines.hpp"
#include "engine/induction/sequitur.hpp"
#include "induction/fixtures.hpp"

namespace mpseq::induction::testing {
namespace {

// Every nonterminal's probabilities sum to 1 within the validator's tolerance, and no finding at all.
void expect_clean(const grammar::GrammarSpec& spec) {
  EXPECT_TRUE(grammar::validate(spec).empty()) << grammar::validate(spec).front().message << "\n"
                                               << text(spec);
  std::map<std::string, double> sum;
  for (const auto& r : spec.rules) sum[r.lhs] += r.p;
  for (const auto& [lhs, total] : sum) EXPECT_NEAR(total, 1.0, 1e-6) << lhs << "\n" << text(spec);
}

// Demonstrations with repeats and counts: "a b c" 3 + 1, "a b" 2, "d" 1 (of 7).
SequenceCorpus counted_corpus() {
  auto c = corpus_of(std::vector<std::string>{"a b c", "a b", "a b c", "d"});
  c.sequences[0].count = 3;
  c.sequences[1].count = 2;
  return c;
}

TEST(Memorise, ParsesExactlyTheDemonstrationsWithTheirFrequencies) {
  const auto spec = memorise(counted_corpus());
  expect_clean(spec);
  ASSERT_EQ(spec.rules.size(), 3u) << text(spec);  // one alternative per distinct demonstration
  const auto g = build(spec);
  ASSERT_TRUE(g);
  const std::map<Sentence, double> expected = {
      {words("a b c"), 4.0 / 7.0}, {words("a b"), 2.0 / 7.0}, {words("d"), 1.0 / 7.0}};
  double total = 0.0;
  for (const auto& [s, p] : expected) {
    EXPECT_NEAR(probability(*g, s), p, 1e-4) << text(spec);
    total += probability(*g, s);
  }
  EXPECT_NEAR(total, 1.0, 1e-9);  // so nothing else is in the language
  for (const auto& s : {"a", "a b c c", "d d", "a b d", "b c"}) EXPECT_FALSE(accepts(*g, words(s))) << s;
  for (const auto& s : sample_sentences(*g, 300, 5)) EXPECT_TRUE(expected.count(s));
}

TEST(Memorise, RoundsManyAlternativesToSumOneAndNamesAroundTerminals) {
  // Seven alternatives with counts 1..7 (probabilities k/28 do not round to four decimals exactly),
  // one terminal called START: the start symbol must take another name.
  SequenceCorpus c;
  for (std::uint64_t k = 1; k <= 7; ++k)
    c.sequences.push_back({{"START", "t" + std::to_string(k)}, k, std::to_string(k)});
  const auto spec = memorise(c);
  expect_clean(spec);
  ASSERT_EQ(spec.start.size(), 1u);
  EXPECT_NE(spec.start.front(), "START");
  const auto g = build(spec);
  ASSERT_TRUE(g);
  EXPECT_NEAR(probability(*g, words("START t7")), 7.0 / 28.0, 1e-4);
}

TEST(Bigram, AcceptsUnseenSequencesOfSeenTransitionsAndNothingElse) {
  // Transitions a->b, b->c, c->a, a->d; a and c begin, c and d end.
  const auto spec = bigram(corpus_of(std::vector<std::string>{"a b c", "c a d"}));
  expect_clean(spec);
  const auto g = build(spec);
  ASSERT_TRUE(g);
  for (const auto& s : {"a b c", "c a d", "a b c a d", "c a b c", "a d", "a b c a b c a b c"})
    EXPECT_TRUE(accepts(*g, words(s))) << s << "\n" << text(spec);
  // An unseen transition (a->c, d->a), a beginning never seen (b), an end never seen (b, a), an
  // unknown terminal.
  for (const auto& s : {"a c", "a d a d", "b c", "a b", "c a", "a b c a x"})
    EXPECT_FALSE(accepts(*g, words(s))) << s << "\n" << text(spec);
}

TEST(Bigram, ProbabilitiesAreTheMaximumLikelihoodTransitionFrequencies) {
  {
    // P(begin a) = 1/2, P(d | a) = 1/2, P(end | d) = 1; P(b | a) = 1/2, P(c | b) = 1, P(end | c) = 1/2.
    const auto g = build(bigram(corpus_of(std::vector<std::string>{"a b c", "c a d"})));
    ASSERT_TRUE(g);
    EXPECT_NEAR(probability(*g, words("a d")), 0.25, 1e-12);
    EXPECT_NEAR(probability(*g, words("a b c")), 0.125, 1e-12);
    EXPECT_NEAR(probability(*g, words("a b c a d")), 0.5 * 0.5 * 1.0 * 0.5 * 0.5 * 1.0, 1e-12);
  }
  {
    // Counts weigh: "a b" three times, "a c" once.
    auto c = corpus_of(std::vector<std::string>{"a b", "a c"});
    c.sequences[0].count = 3;
    const auto spec = bigram(c);
    expect_clean(spec);
    const auto g = build(spec);
    ASSERT_TRUE(g);
    EXPECT_NEAR(probability(*g, words("a b")), 0.75, 1e-12);
    EXPECT_NEAR(probability(*g, words("a c")), 0.25, 1e-12);
  }
}

TEST(Bigram, RepetitionGeneralisesToAnyNumberOfRounds) {
  const auto g =
      build(bigram(corpus_of(std::vector<std::string>{"pick place home", "pick place pick place home"})));
  ASSERT_TRUE(g);
  EXPECT_TRUE(accepts(*g, words("pick place pick place pick place pick place pick place home")));
  EXPECT_FALSE(accepts(*g, words("pick pick place home")));
}

// --- SEQUITUR --------------------------------------------------------------------------------

std::vector<Symbol> letters(const std::string& s) {
  std::vector<Symbol> out;
  for (char ch : s) out.push_back(static_cast<Symbol>(ch - 'a'));
  return out;
}

void expand(const SequiturGrammar& g, Symbol s, std::vector<Symbol>& out, int depth = 0) {
  ASSERT_LT(depth, 1000) << "the rules are cyclic";
  if (!is_nonterminal(s)) {
    out.push_back(s);
    return;
  }
  ASSERT_LT(nonterminal_index(s), g.rules.size());
  for (Symbol t : g.rules[nonterminal_index(s)]) expand(g, t, out, depth + 1);
}

std::vector<Symbol> expanded(const SequiturGrammar& g, const std::vector<Symbol>& body) {
  std::vector<Symbol> out;
  for (Symbol s : body) expand(g, s, out);
  return out;
}

// SEQUITUR's two properties, checked on the finished grammar independently of how it was built:
// no digram occurs twice without overlapping in all the bodies (the top-level ones included), and
// every rule is used at least twice (so each has a body of two symbols or more, too).
std::vector<std::string> violations(const SequiturGrammar& g) {
  std::vector<std::string> out;
  std::vector<const std::vector<Symbol>*> bodies;
  for (const auto& b : g.sequences) bodies.push_back(&b);
  for (const auto& b : g.rules) bodies.push_back(&b);
  std::map<std::pair<Symbol, Symbol>, std::vector<std::pair<std::size_t, std::size_t>>> at;
  std::vector<std::size_t> uses(g.rules.size(), 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& body = *bodies[b];
    for (std::size_t k = 0; k < body.size(); ++k) {
      if (is_nonterminal(body[k]) && nonterminal_index(body[k]) < uses.size())
        ++uses[nonterminal_index(body[k])];
      if (k + 1 < body.size()) at[{body[k], body[k + 1]}].push_back({b, k});
    }
  }
  for (const auto& [digram, places] : at)
    for (std::size_t i = 0; i < places.size(); ++i)
      for (std::size_t j = i + 1; j < places.size(); ++j)
        if (places[i].first != places[j].first || places[j].second - places[i].second >= 2)
          out.push_back("digram (" + std::to_string(digram.first) + ", " + std::to_string(digram.second) +
                        ") occurs twice");
  for (std::size_t r = 0; r < g.rules.size(); ++r) {
    if (uses[r] < 2)
      out.push_back("rule " + std::to_string(r) + " is used " + std::to_string(uses[r]) + " times");
    if (g.rules[r].size() < 2) out.push_back("rule " + std::to_string(r) + " has a body of one symbol");
  }
  return out;
}

std::string show(const SequiturGrammar& g) {
  const auto symbols = [](const std::vector<Symbol>& body) {
    std::string s;
    for (Symbol x : body)
      s += is_nonterminal(x) ? " R" + std::to_string(nonterminal_index(x))
                             : " " + std::string(1, char('a' + x));
    return s;
  };
  std::string out;
  for (const auto& b : g.sequences) out += "S ->" + symbols(b) + "\n";
  for (std::size_t r = 0; r < g.rules.size(); ++r)
    out += "R" + std::to_string(r) + " ->" + symbols(g.rules[r]) + "\n";
  return out;
}

const Symbol R0 = nonterminal_symbol(0), R1 = nonterminal_symbol(1);

TEST(Sequitur, AbcdbcabcdGivesThePapersGrammar) {
  // By hand: "bc" repeats (A -> b c: S -> a A d A), then "a A" (B -> a A: S -> B d A B), then "B d"
  // (C -> B d: S -> C A C), and B, now used once, is written out: C -> a A d. The paper's S -> C A C,
  // A -> b c, C -> a A d; numbered from the start: R0 = C, R1 = A.
  const auto g = sequitur_grammar({letters("abcdbcabcd")});
  EXPECT_TRUE(violations(g).empty()) << show(g);
  ASSERT_EQ(g.sequences.size(), 1u);
  EXPECT_EQ(g.sequences[0], (std::vector<Symbol>{R0, R1, R0})) << show(g);
  ASSERT_EQ(g.rules.size(), 2u) << show(g);
  EXPECT_EQ(g.rules[0], (std::vector<Symbol>{0, R1, 3})) << show(g);
  EXPECT_EQ(g.rules[1], letters("bc")) << show(g);
}

TEST(Sequitur, AbcabdabcabdAndRunsGiveThePapersGrammars) {
  {
    // S -> B B, B -> A c A d, A -> a b.
    const auto g = sequitur_grammar({letters("abcabdabcabd")});
    EXPECT_TRUE(violations(g).empty()) << show(g);
    EXPECT_EQ(g.sequences[0], (std::vector<Symbol>{R0, R0})) << show(g);
    ASSERT_EQ(g.rules.size(), 2u) << show(g);
    EXPECT_EQ(g.rules[0], (std::vector<Symbol>{R1, 2, R1, 3})) << show(g);
    EXPECT_EQ(g.rules[1], letters("ab")) << show(g);
  }
  {
    // A run: "aaa" has one (overlapping) digram and no rule; "aaaa" is S -> A A, A -> a a.
    EXPECT_TRUE(sequitur_grammar({letters("aaa")}).rules.empty());
    const auto g = sequitur_grammar({letters("aaaa")});
    EXPECT_EQ(g.sequences[0], (std::vector<Symbol>{R0, R0})) << show(g);
    ASSERT_EQ(g.rules.size(), 1u) << show(g);
    EXPECT_EQ(g.rules[0], letters("aa"));
  }
}

TEST(Sequitur, InvariantsHoldAndEverySequenceIsRegeneratedOnRandomInputs) {
  // Small alphabets make long repeats, runs and rules within rules; several sequences a call share
  // the rules, never across the separators.
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    Random r(seed);
    const auto alphabet = 2 + r.below(3);
    std::vector<std::vector<Symbol>> input(1 + r.below(4));
    for (auto& s : input) {
      s.resize(1 + r.below(40));
      for (auto& x : s) x = static_cast<Symbol>(r.below(alphabet));
    }
    const auto g = sequitur_grammar(input);
    const auto problems = violations(g);
    ASSERT_TRUE(problems.empty()) << "seed " << seed << ": " << problems.front() << "\n" << show(g);
    ASSERT_EQ(g.sequences.size(), input.size());
    for (std::size_t i = 0; i < input.size(); ++i)
      ASSERT_EQ(expanded(g, g.sequences[i]), input[i]) << "seed " << seed;
  }
}

TEST(Sequitur, GrammarRegeneratesExactlyTheDemonstrationsWithTheirFrequencies) {
  auto c = corpus_of(std::vector<std::string>{
      "pick close place open home", "pick close place open pick close place open home",
      "pick close place open home",
      "pick close place open pick close place open pick close place open home"});
  c.sequences[0].count = 2;
  const auto spec = sequitur(c);
  expect_clean(spec);
  const auto g = build(spec);
  ASSERT_TRUE(g);
  // START has one alternative per distinct demonstration; the rules (one alternative each) are shared.
  std::size_t start_rules = 0;
  for (const auto& r : spec.rules) {
    if (r.lhs == "START")
      ++start_rules;
    else
      EXPECT_EQ(r.p, 1.0) << text(spec);
  }
  EXPECT_EQ(start_rules, 3u) << text(spec);
  EXPECT_GE(spec.rules.size(), 4u) << "the repeated round should be a rule\n" << text(spec);
  const std::map<Sentence, double> expected = {
      {c.sequences[0].terminals, 0.6}, {c.sequences[1].terminals, 0.2}, {c.sequences[3].terminals, 0.2}};
  double total = 0.0;
  for (const auto& [s, p] : expected) {
    EXPECT_NEAR(probability(*g, s), p, 1e-4) << text(spec);
    total += probability(*g, s);
  }
  EXPECT_NEAR(total, 1.0, 1e-9) << "the language is exactly the demonstrations";
  for (const auto& s : sample_sentences(*g, 300, 3)) EXPECT_TRUE(expected.count(s));
  EXPECT_FALSE(
      accepts(*g, words("pick close place open pick close place open pick close place open pick close "
                        "place open home")));
}

TEST(Sequitur, RuleNamesAvoidTerminalNames) {
  const auto spec = sequitur(corpus_of(std::vector<std::string>{"START R1 START R1 x", "R1 R2 START R1"}));
  expect_clean(spec);
  const auto g = build(spec);
  ASSERT_TRUE(g);
  EXPECT_TRUE(accepts(*g, words("START R1 START R1 x")));
  EXPECT_TRUE(accepts(*g, words("R1 R2 START R1")));
}

TEST(Baselines, AllThreeBuildAndKeepDeclaredTerminalAttributes) {
  const auto truth = load(R"(
START -> MOVE (1.00)
MOVE -> pick_near TO (0.40) | pick_far TO (0.60)
TO -> LEFT home (0.47) | RIGHT home (0.53)
LEFT -> close place_left open (1.00)
RIGHT -> close place_right open (1.00)
)");
  ASSERT_TRUE(truth);
  auto c = corpus_of(sample_sentences(*truth, 60, 4));
  c.terminals["pick_near"] = grammar::TerminalAttributes{"pick", {"object"}};
  for (const auto& spec : {memorise(c), bigram(c), sequitur(c)}) {
    expect_clean(spec);
    ASSERT_TRUE(build(spec));
    ASSERT_TRUE(spec.terminals.count("pick_near")) << text(spec);
    EXPECT_EQ(spec.terminals.at("pick_near").primitive, "pick");
  }
}

}  // namespace
}  // namespace mpseq::induction::testing
