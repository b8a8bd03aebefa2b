// PerturbPreparation (interaction_solver.h): a bridge preparation to first
// order about another, for the finite differences of calibrated bridge values.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "brvean/interaction_solver.h"
#include "config/config_loader.h"
#include "small_deck.h"

namespace brvean {
namespace {

Config SmallDeck(const char* method = "modal", bool friction = true) {
  ConfigDocument doc = ConfigDocumentFromString(brvean_test::kSmallDeck +
                                                    "road: {approach: 6.0, roughness: {model: psd, coefficient: "
                                                    "4.0e-6, seed: 3}}\nanalysis: {time_step: 0.001, "
                                                    "free_vibration: 0.3, method: " +
                                                    std::string(method) + ", modes: 12}\n",
                                                "small_deck");
  if (!friction) ApplyOverride(&doc, "vehicles[0].interleaf_friction=0");
  return ParseConfig(doc);
}

// A beam whose EI is scaled by 1 + h: K' = (1 + h) K, M' = M, so exactly
// lambda' = (1 + h) lambda with the same shapes, and K'^-1 = K^-1 / (1 + h).
// First-order theory gives lambda + phi^T (h K) phi = (1 + h) lambda, no
// coupling (phi_j^T K phi_i = 0), no part outside the modes (K^-1 h K phi =
// h phi is projected out): the frequencies to the eigen solve's own accuracy
// (phi^T K phi = lambda to ~1e-8 for Lanczos vectors converged to 1e-12,
// times h; measured 3.8e-12), the shapes to round-off. The
// flexibility is first order, F (1 - h) against F / (1 + h): its relative
// error is h^2 / (1 + h) ... h^2, asserted between 0.9 h^2 and 1.1 h^2.
TEST(PerturbPreparation, ScaledBeamStiffnessIsExactExceptTheFlexibilitysSecondOrder) {
  Config c;
  c.bridge.type = BridgeType::kBeam;
  c.bridge.span = 20.0;
  c.bridge.flexural_rigidity = 1.2e10;
  c.bridge.mass_per_length = 9000.0;
  c.bridge.mesh_longitudinal = 30;
  c.analysis.method = SolverMethod::kModal;
  c.analysis.modes = 10;
  c.outputs.deflections = {{"mid", 10.0, 0.0}};
  const auto base = PrepareBridge(c);
  const double h = 1e-3;
  Config cp = c;
  cp.bridge.flexural_rigidity *= 1 + h;
  const auto perturbed = PerturbPreparation(base, cp);
  ASSERT_TRUE(perturbed);
  EXPECT_EQ(perturbed->key, PreparationKey(cp));
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(perturbed->modes.omega(i) / (base->modes.omega(i) * std::sqrt(1 + h)), 1.0, 1e-10) << i;
    EXPECT_LT((perturbed->modes.shapes.col(i) - base->modes.shapes.col(i)).norm(),
              1e-9 * base->modes.shapes.col(i).norm())
        << i;
  }
  const std::vector<int> w = {4, 17, 30, 31};
  const Matrix exact = base->static_flexibility(w)->at_w / (1 + h);
  const double error = (perturbed->static_flexibility(w)->at_w - exact).norm() / exact.norm();
  EXPECT_GT(error, 0.9 * h * h);
  EXPECT_LT(error, 1.1 * h * h);
  // K'^-1 b likewise.
  const Vector b = Vector::LinSpaced(base->model->dof_count(), 1.0, 2.0);
  const Vector x = perturbed->solve_stiffness(b), x_exact = base->solve_stiffness(b) / (1 + h);
  EXPECT_NEAR((x - x_exact).norm() / x_exact.norm(), h * h, 0.1 * h * h);
}

// The small deck (modal, 12 modes, 1 ms) crossed by its truck (without
// interleaf friction: a smooth response to differentiate) on a rough road:
// d outputs / d value by central differences on perturbed preparations
// (PerturbPreparation at p +- h) against central differences of fresh ones
// (Lanczos and factorisation at p +- h: an independent computation). Both
// are O(h^2) off the derivative; the perturbed one also misses what three
// iterations leave of each mode's part outside the 12 (a factor
// lambda_i / lambda_13 an iteration) and the second order of the modes.
// Measured for h = 1e-3: 4e-5 (girder E, deck density), 1e-4 (deck E),
// 2.9e-3 (torsion ratio: the torsional modes near the 12th, where the
// iterations gain little: 2.4e-3 with six, 4.7e-3 with one); required
// < 5e-3. With
// the perturbation dropped (the base preparation under the new key) the
// column is 0: the test can fail.
TEST(PerturbPreparation, DeckColumnsMatchCentralDifferencesOfFreshPreparations) {
  const Config c = SmallDeck("modal", /*friction=*/false);
  const auto base = PrepareBridge(c);
  struct Value {
    const char* name;
    void (*scale)(Config*, double);
  };
  const Value values[] = {
      {"girders.youngs_modulus", [](Config* x, double f) { for (double& e : x->bridge.girders.youngs_modulus) e *= f; }},
      {"girders.torsion_ratio", [](Config* x, double f) { for (double& r : x->bridge.girders.torsion_ratio) r *= f; }},
      {"deck.youngs_modulus", [](Config* x, double f) { x->bridge.deck.youngs_modulus *= f; }},
      {"deck.density", [](Config* x, double f) { x->bridge.deck.density *= f; }},
  };
  const double h = 1e-3;
  for (const Value& v : values) {
    Config plus = c, minus = c;
    v.scale(&plus, 1 + h);
    v.scale(&minus, 1 - h);
    const auto p_plus = PerturbPreparation(base, plus), p_minus = PerturbPreparation(base, minus);
    ASSERT_TRUE(p_plus && p_minus) << v.name;
    const Matrix fresh = Simulate(plus).outputs - Simulate(minus).outputs;
    const Matrix perturbed = Simulate(plus, p_plus.get()).outputs - Simulate(minus, p_minus.get()).outputs;
    const double error = (perturbed - fresh).norm() / fresh.norm();
    std::printf("%-24s perturbed central column off the fresh one by %.3e\n", v.name, error);
    EXPECT_LT(error, 5e-3) << v.name;
  }
}

// Where first order does not apply: the full method (no modes to perturb), a
// changed mesh (another dof set), a base that is itself perturbed, a change
// that is not small (the deck's E doubled: |dK| / |K| ~ 0.5 > 0.05).
TEST(PerturbPreparation, DeclinesWhatItCannotPerturb) {
  const Config full = SmallDeck("full");
  EXPECT_FALSE(PerturbPreparation(PrepareBridge(full), full));
  const Config c = SmallDeck();
  const auto base = PrepareBridge(c);
  Config finer = c;
  finer.bridge.mesh_longitudinal += 2;
  EXPECT_FALSE(PerturbPreparation(base, finer));
  Config stiffer = c;
  stiffer.bridge.deck.youngs_modulus *= 1.001;
  const auto once = PerturbPreparation(base, stiffer);
  ASSERT_TRUE(once);
  EXPECT_FALSE(PerturbPreparation(once, stiffer));
  EXPECT_FALSE(PerturbPreparation(nullptr, stiffer));
  Config doubled = c;
  doubled.bridge.deck.youngs_modulus *= 2;
  EXPECT_FALSE(PerturbPreparation(base, doubled));
}

}  // namespace
}  // namespace brvean
