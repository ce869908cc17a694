#include "engine/grammar/expression_evaluator.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace mpseq::grammar {
namespace {

using Op = ExpressionNode::Op;

Error runtime(const ExpressionNode& n, const std::string& what) {
  return Error::invalid(what + " (at character " + std::to_string(n.offset + 1) + ")");
}

class Evaluator {
 public:
  Evaluator(const Expression& e, const ReferenceValues& values) : e_(e), values_(values) {}

  Expected<Value> eval(std::uint32_t i) {
    const auto& n = e_.nodes[i];
    switch (n.op) {
      case Op::literal:
        return n.literal;
      case Op::reference:
        return values_(n.reference);
      case Op::logical_and:
      case Op::logical_or: {
        auto a = eval(n.args[0]);
        if (!a) return a;
        if (n.op == Op::logical_and ? !a->b : a->b) return *a;  // short-circuit
        return eval(n.args[1]);
      }
      case Op::if_then_else: {
        auto c = eval(n.args[0]);
        if (!c) return c;
        auto v = eval(n.args[c->b ? 1 : 2]);
        if (v && n.type == ValueType::real) return Value::real(v->as_real());
        return v;
      }
      default:
        break;
    }
    std::vector<Value> a;
    a.reserve(n.args.size());
    for (auto arg : n.args) {
      auto v = eval(arg);
      if (!v) return v;
      a.push_back(*v);
    }
    return apply(n, a);
  }

 private:
  Expected<Value> real_result(const ExpressionNode& n, double r) {
    if (!std::isfinite(r))
      return runtime(n, std::string("'") + operator_text(n.op) + "' gives a result that is not finite");
    return Value::real(r);
  }

  Expected<Value> apply(const ExpressionNode& n, const std::vector<Value>& a) {
    const bool ints = n.type == ValueType::integer;
    constexpr auto kMin = std::numeric_limits<std::int64_t>::min();
    auto overflow = [&] {
      return runtime(n, std::string("integer overflow in '") + operator_text(n.op) + "'");
    };
    switch (n.op) {
      case Op::negate:
        if (ints) {
          if (a[0].i == kMin) return overflow();
          return Value::integer(-a[0].i);
        }
        return real_result(n, -a[0].r);
      case Op::abs:
        if (ints) {
          if (a[0].i == kMin) return overflow();
          return Value::integer(a[0].i < 0 ? -a[0].i : a[0].i);
        }
        return real_result(n, std::fabs(a[0].r));
      case Op::logical_not:
        return Value::boolean(!a[0].b);
      case Op::add:
      case Op::subtract:
      case Op::multiply: {
        if (ints) {
          std::int64_t r = 0;
          const bool bad = n.op == Op::add        ? __builtin_add_overflow(a[0].i, a[1].i, &r)
                           : n.op == Op::subtract ? __builtin_sub_overflow(a[0].i, a[1].i, &r)
                                                  : __builtin_mul_overflow(a[0].i, a[1].i, &r);
          if (bad) return overflow();
          return Value::integer(r);
        }
        const double x = a[0].as_real(), y = a[1].as_real();
        return real_result(n, n.op == Op::add ? x + y : n.op == Op::subtract ? x - y : x * y);
      }
      case Op::divide:
      case Op::remainder:
        if (ints) {
          if (a[1].i == 0) return runtime(n, "division by zero");
          if (a[0].i == kMin && a[1].i == -1) {
            if (n.op == Op::remainder) return Value::integer(0);
            return overflow();
          }
          return Value::integer(n.op == Op::divide ? a[0].i / a[1].i : a[0].i % a[1].i);
        }
        if (a[1].as_real() == 0.0) return runtime(n, "division by zero");
        return real_result(n, a[0].as_real() / a[1].as_real());
      case Op::min:
      case Op::max: {
        Value best = a[0];
        for (std::size_t k = 1; k < a.size(); ++k) {
          const bool better =
              ints ? (n.op == Op::min ? a[k].i < best.i : a[k].i > best.i)
                   : (n.op == Op::min ? a[k].as_real() < best.as_real() : a[k].as_real() > best.as_real());
          if (better) best = a[k];
        }
        return ints ? best : Value::real(best.as_real());
      }
      case Op::less:
      case Op::less_equal:
      case Op::greater:
      case Op::greater_equal: {
        // Two ints compare exactly; a mixed pair as reals.
        const bool exact = a[0].type == ValueType::integer && a[1].type == ValueType::integer;
        auto cmp = [&](auto x, auto y) {
          switch (n.op) {
            case Op::less:
              return x < y;
            case Op::less_equal:
              return x <= y;
            case Op::greater:
              return x > y;
            default:
              return x >= y;
          }
        };
        return Value::boolean(exact ? cmp(a[0].i, a[1].i) : cmp(a[0].as_real(), a[1].as_real()));
      }
      case Op::equal:
      case Op::not_equal: {
        bool same;
        if (a[0].type == ValueType::boolean)
          same = a[0].b == a[1].b;
        else if (a[0].type == ValueType::integer && a[1].type == ValueType::integer)
          same = a[0].i == a[1].i;
        else
          same = a[0].as_real() == a[1].as_real();
        return Value::boolean(n.op == Op::equal ? same : !same);
      }
      default:
        return Error{ErrorCode::internal, "unknown operation", {}};
    }
  }

  const Expression& e_;
  const ReferenceValues& values_;
};

}  // namespace

Expected<Value> evaluate(const Expression& expression, const ReferenceValues& value_of) {
  return Evaluator(expression, value_of).eval(expression.root);
}

Expected<Value> evaluate_node(const Expression& expression, std::uint32_t node,
                              const ReferenceValues& value_of) {
  return Evaluator(expression, value_of).eval(node);
}

}  // namespace mpseq::grammar
