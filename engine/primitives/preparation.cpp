#include "engine/primitives/preparation.hpp"

#include <utility>

#include "engine/primitives/promp.hpp"

namespace mpseq::primitives {

PrimitivePtr prepare(const PrimitivePtr& primitive, const Preparation& preparation) {
  if (const auto* promp = dynamic_cast<const ProMP*>(primitive.get()))
    return promp->prepared(preparation.trajectory_samples);
  return primitive;
}

std::shared_ptr<const Library> prepare(Library model, std::string content_id,
                                       const Preparation& preparation) {
  for (auto& [name, primitive] : model.primitives) primitive = prepare(primitive, preparation);
  model.content_id = std::move(content_id);
  return std::make_shared<const Library>(std::move(model));
}

}  // namespace mpseq::primitives
