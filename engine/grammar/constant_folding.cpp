#include "engine/grammar/constant_folding.hpp"

#include <vector>

#include "engine/grammar/expression_evaluator.hpp"

namespace mpseq::grammar {

std::optional<ExpressionProblem> check_constants(const Expression& e) {
  std::vector<char> constant(e.nodes.size(), 1);
  // Children come before parents in the node list (they are added first).
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const auto& n = e.nodes[i];
    if (n.op == ExpressionNode::Op::reference) constant[i] = 0;
    for (auto arg : n.args) constant[i] = constant[i] && constant[arg];
  }
  const ReferenceValues none = [](std::uint32_t) { return Value{}; };
  std::vector<std::optional<Value>> value(e.nodes.size());
  for (std::size_t i = 0; i < e.nodes.size(); ++i) {
    const auto& n = e.nodes[i];
    if (constant[i]) {
      auto v = evaluate_node(e, static_cast<std::uint32_t>(i), none);
      if (!v) return ExpressionProblem{n.offset, "this part always fails: " + v.error().message};
      value[i] = *v;
    } else if ((n.op == ExpressionNode::Op::divide || n.op == ExpressionNode::Op::remainder) &&
               value[n.args[1]] && value[n.args[1]]->as_real() == 0.0) {
      return ExpressionProblem{n.offset, "this part always fails: division by zero"};
    }
  }
  return std::nullopt;
}

}  // namespace mpseq::grammar
