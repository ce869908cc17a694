#pragma once
// Which primitive can follow which (the IJRR restriction of grammar induction): b can follow a when
// b's start (phase 0) reaches the point where a ends (its mean at phase 1), by the same
// reachability the evaluation tests at every transition (scheme (10), step 1).
#include <map>
#include <string>
#include <vector>

#include "engine/core/expected.hpp"
#include "engine/grammar/grammar.hpp"
#include "engine/primitives/library.hpp"

namespace mpseq::induction {

struct Connectibility {
  std::vector<std::string> terminals;
  std::vector<bool> follows;  // follows[a * n + b]: terminal b may come right after terminal a

  bool allows(const std::string& a, const std::string& b) const;
};

// Over the given terminals, each running the primitive its declaration names (or its own name).
// Fails naming every terminal whose primitive the library lacks.
Expected<Connectibility> connectibility(const primitives::Library& library,
                                        const std::vector<std::string>& terminals,
                                        const std::map<std::string, grammar::TerminalAttributes>& declared,
                                        const primitives::ReachOptions& reach = {});

}  // namespace mpseq::induction
