// Preparing a library (preparation.hpp): every primitive is the same model with its derived data
// built, the library keeps its name, dimensions and primitives' names, and carries its content id;
// the tables built are the ones computed on demand, to the bit.
#include "engine/primitives/preparation.hpp"

#include <cstring>

#include <gtest/gtest.h>

#include "engine/primitives/basis_tables.hpp"
#include "engine/primitives/dmp.hpp"
#include "engine/primitives/promp.hpp"
#include "engine/primitives/reach_search.hpp"
#include "tests/primitives/fixtures.hpp"

namespace mpseq::primitives {
namespace {

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(Preparation, ALibraryKeepsItsModelAndCarriesItsContentId) {
  Random rng(91);
  Library model;
  model.name = "two";
  model.dims = {"x", "y"};
  const auto a = testing::random_promp(rng, 2, 6);
  const auto b = testing::random_promp(rng, 2, 4);
  model.primitives["a"] = a;
  model.primitives["b"] = b;
  const auto library = prepare(model, "id-of-two");
  EXPECT_EQ(library->name, "two");
  EXPECT_EQ(library->dims, model.dims);
  EXPECT_EQ(library->content_id, "id-of-two");
  EXPECT_TRUE(library->key("a").known());
  ASSERT_EQ(library->primitives.size(), 2u);
  for (const auto& [name, original] : {std::pair{"a", a}, std::pair{"b", b}}) {
    const auto* prepared = dynamic_cast<const ProMP*>(library->find(name).get());
    ASSERT_NE(prepared, nullptr) << name;
    EXPECT_NE(prepared, original.get()) << name << ": a prepared primitive is built anew";
    EXPECT_EQ(prepared->basis().n, original->basis().n);
    EXPECT_TRUE(same_bits(prepared->mean(), original->mean())) << name;
    EXPECT_TRUE(same_bits(prepared->cov(), original->cov())) << name;
    EXPECT_TRUE(same_bits(prepared->noise(), original->noise())) << name;
  }
  // The model itself is untouched.
  EXPECT_EQ(model.primitives["a"].get(), a.get());
  EXPECT_TRUE(model.content_id.empty());
}

TEST(Preparation, ADmpIsItsOwnPreparedForm) {
  const GaussianBasis basis{5, 0.5};
  auto dmp = DMP::create(basis, DmpGains{}, Eigen::VectorXd::Zero(5),
                         Gaussian{Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1) * 1e-4},
                         Gaussian{Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Identity(1, 1) * 1e-4},
                         Eigen::VectorXd::Constant(1, 1e-4));
  ASSERT_TRUE(dmp) << dmp.error().message;
  const PrimitivePtr p = *dmp;
  EXPECT_EQ(prepare(p).get(), p.get());
}

TEST(BasisTables, BuiltTablesAreTheComputedOnes) {
  const GaussianBasis basis{9, 0.7};
  const BasisTables tables(basis, {50, 3, 50, 0});
  EXPECT_EQ(tables.sample_counts(), (std::vector<int>{50, 3}));  // duplicates and empty counts dropped
  for (int samples : {50, 3}) {
    ASSERT_NE(tables.table(samples), nullptr);
    EXPECT_TRUE(same_bits(*tables.table(samples), evenly_spaced_activations(basis, samples)));
  }
  EXPECT_EQ(tables.table(kPhaseGridPoints), &tables.grid());
  EXPECT_TRUE(same_bits(tables.grid(), evenly_spaced_activations(basis, kPhaseGridPoints)));
  EXPECT_EQ(tables.table(37), nullptr);
  Eigen::MatrixXd scratch;
  EXPECT_EQ(&tables.evenly_spaced(50, scratch), tables.table(50));
  EXPECT_EQ(&tables.evenly_spaced(37, scratch), &scratch);
  EXPECT_TRUE(same_bits(scratch, evenly_spaced_activations(basis, 37)));
}

}  // namespace
}  // namespace mpseq::primitives
