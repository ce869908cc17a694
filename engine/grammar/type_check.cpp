#include "engine/grammar/type_check.hpp"

#include <string>

#include "engine/grammar/constant_folding.hpp"

namespace mpseq::grammar {
namespace {

using Op = ExpressionNode::Op;

bool numeric(ValueType t) {
  return t == ValueType::integer || t == ValueType::real;
}

class Checker {
 public:
  Checker(Expression& e, const ReferenceTypes& types) : e_(e), types_(types) {}

  std::optional<ExpressionProblem> run() {
    check(e_.root);
    return problem_;
  }

 private:
  void problem(std::size_t offset, std::string message) {
    if (!problem_) problem_ = ExpressionProblem{offset, std::move(message)};
  }
  ValueType check(std::uint32_t i) {
    auto& n = e_.nodes[i];
    std::vector<ValueType> a;
    for (auto arg : n.args) a.push_back(check(arg));
    auto need_numeric = [&](std::size_t k) {
      if (!numeric(a[k]))
        problem(e_.nodes[n.args[k]].start,
                std::string("'") + operator_text(n.op) + "' needs a number here, not a bool");
    };
    auto need_bool = [&](std::size_t k) {
      if (a[k] != ValueType::boolean)
        problem(e_.nodes[n.args[k]].start, std::string("'") + operator_text(n.op) +
                                               "' needs a bool here, not " +
                                               (a[k] == ValueType::integer ? "an int" : "a real"));
    };
    auto widest = [&]() {
      for (auto t : a)
        if (t == ValueType::real) return ValueType::real;
      return ValueType::integer;
    };
    switch (n.op) {
      case Op::literal:
        n.type = n.literal.type;
        break;
      case Op::reference: {
        std::string why;
        auto t = types_(e_.references[n.reference], why);
        n.type = t.value_or(ValueType::integer);
        if (!t) problem(n.offset, why);
        break;
      }
      case Op::negate:
      case Op::abs:
        need_numeric(0);
        n.type = widest();
        break;
      case Op::logical_not:
        need_bool(0);
        n.type = ValueType::boolean;
        break;
      case Op::add:
      case Op::subtract:
      case Op::multiply:
      case Op::divide:
      case Op::min:
      case Op::max:
        for (std::size_t k = 0; k < a.size(); ++k) need_numeric(k);
        n.type = widest();
        break;
      case Op::remainder:
        for (std::size_t k = 0; k < 2; ++k)
          if (a[k] != ValueType::integer) problem(e_.nodes[n.args[k]].start, "'%' needs ints on both sides");
        n.type = ValueType::integer;
        break;
      case Op::less:
      case Op::less_equal:
      case Op::greater:
      case Op::greater_equal:
        need_numeric(0);
        need_numeric(1);
        n.type = ValueType::boolean;
        break;
      case Op::equal:
      case Op::not_equal:
        if (numeric(a[0]) != numeric(a[1]))
          problem(n.offset, std::string("'") + operator_text(n.op) + "' compares a bool with a number");
        n.type = ValueType::boolean;
        break;
      case Op::logical_and:
      case Op::logical_or:
        need_bool(0);
        need_bool(1);
        n.type = ValueType::boolean;
        break;
      case Op::if_then_else:
        need_bool(0);
        if (numeric(a[1]) && numeric(a[2]))
          n.type =
              (a[1] == ValueType::real || a[2] == ValueType::real) ? ValueType::real : ValueType::integer;
        else if (a[1] == ValueType::boolean && a[2] == ValueType::boolean)
          n.type = ValueType::boolean;
        else {
          problem(n.offset, "the two branches of 'if' have different types (a bool and a number)");
          n.type = a[1];
        }
        break;
    }
    return n.type;
  }

  Expression& e_;
  const ReferenceTypes& types_;
  std::optional<ExpressionProblem> problem_;
};

}  // namespace

std::optional<ExpressionProblem> type_check(Expression& expression, const ReferenceTypes& types) {
  if (auto p = Checker(expression, types).run()) return p;
  return check_constants(expression);
}

}  // namespace mpseq::grammar
