// Noise parameters per DOF ({"<DOF>": value, "default": value}) for the filters whose state is
// [z; ż] of the DOFs (errorEKF, DEKF, UKF), and the errors for names that are not DOFs.
#include <catch2/catch.hpp>

#include "cekf.hpp"
#include "dekf.hpp"
#include "error_ekf.hpp"
#include "protocol.hpp"
#include "ukf.hpp"

namespace {
testing::Protocol fivebar() { return testing::Protocol("fivebar", {{"encoder", {{"attach", "crank1"}}}}, 10, 0.1); }

std::vector<std::string> dofNames(const mbobs::Model& model) {
  std::vector<std::string> out;
  const auto names = model.coordinateNames();
  for (const int c : model.independentIndices()) out.push_back(names[static_cast<std::size_t>(c)]);
  return out;
}

template <class F>
void checkInitialCovariance() {
  auto protocol = fivebar();
  const auto dofs = dofNames(*protocol.filterModel);
  REQUIRE(dofs.size() == 2);
  auto setup = protocol.setup;
  // An explicit json temporary, not `parameters = {{...}}`: in this function template clang 14
  // leaks the object that assignment replaces (operator='s by-value argument apparently never
  // destroyed; LeakSanitizer in the sanitizer suite, reproduced in a 15-line program; gcc with
  // ASan and valgrind on the Release build see no leak).
  setup.parameters = nlohmann::json{{"init_var_z", {{dofs[1], 0.25}, {"default", 0.5}}},
                                    {"init_var_zp", {{dofs[0], 2.0}}}};
  F filter;
  filter.initialize(setup);
  const auto& P = filter.covariance();
  const auto layout = filter.layout();
  CHECK(P(layout.position[0], layout.position[0]) == 0.5);
  CHECK(P(layout.position[1], layout.position[1]) == 0.25);
  CHECK(P(layout.velocity[0], layout.velocity[0]) == 2.0);
  // The DOF not named keeps the filter's own default (the same as a scalar left out).
  F plain;
  auto defaults = protocol.setup;
  defaults.parameters = nlohmann::json::object();
  plain.initialize(defaults);
  CHECK(P(layout.velocity[1], layout.velocity[1]) == plain.covariance()(layout.velocity[1], layout.velocity[1]));
  // The resolved parameters read back to the same filter.
  F again;
  auto resolved = protocol.setup;
  resolved.parameters = filter.resolvedParameters();
  again.initialize(resolved);
  CHECK(again.covariance() == P);
}
}  // namespace

TEST_CASE("per-DOF noise: init_var_z and init_var_zp set the initial covariance DOF by DOF", "[filters][noise]") {
  checkInitialCovariance<mbobs::filters::ErrorEkf>();
  checkInitialCovariance<mbobs::filters::Dekf>();
  checkInitialCovariance<mbobs::filters::Ukf>();
}

TEST_CASE("per-DOF noise: a DOF's plant noise changes that DOF's estimate only through the filter",
          "[filters][noise]") {
  // An encoder on crank 1 of the five-bar: P stays block-diagonal per DOF, so the second DOF's
  // plant noise cannot change the run, and the first DOF's can.
  auto protocol = fivebar();
  const auto dofs = dofNames(*protocol.filterModel);
  const auto make = [] { return std::make_unique<mbobs::filters::ErrorEkf>(); };
  const double q = 0.5;
  const auto scalar = protocol.run(make, {{"transition_noise_zpp", q}}, true);
  const auto same = protocol.run(make, {{"transition_noise_zpp", {{"default", q}}}}, true);
  const auto second = protocol.run(make, {{"transition_noise_zpp", {{"default", q}, {dofs[1], 10 * q}}}}, true);
  const auto first = protocol.run(make, {{"transition_noise_zpp", {{"default", q}, {dofs[0], 10 * q}}}}, true);
  CHECK(same.q == scalar.q);
  CHECK(second.q == scalar.q);
  CHECK((first.q - scalar.q).cwiseAbs().maxCoeff() > 1e-9);
}

TEST_CASE("per-DOF noise: names that are not DOFs and objects where none is taken are refused",
          "[filters][noise]") {
  auto protocol = fivebar();
  const auto dofs = dofNames(*protocol.filterModel);
  auto setup = protocol.setup;
  setup.parameters = {{"transition_noise_zpp", {{"no_such_dof", 1.0}}}};
  mbobs::filters::ErrorEkf e;
  CHECK_THROWS_AS(e.initialize(setup), mbobs::InputError);
  CHECK_THROWS_WITH(e.initialize(setup), Catch::Contains("transition_noise_zpp/no_such_dof") &&
                                             Catch::Contains("not a DOF of model 'fivebar'") &&
                                             Catch::Contains(dofs[0]) && Catch::Contains(dofs[1]));
  mbobs::filters::Dekf d;
  CHECK_THROWS_WITH(d.initialize(setup), Catch::Contains("filter 'DEKF' parameters/transition_noise_zpp/no_such_dof"));
  setup.parameters = {{"init_var_z", {{dofs[0], -1.0}}}};
  CHECK_THROWS_WITH(e.initialize(setup), Catch::Contains("init_var_z/" + dofs[0]) &&
                                             Catch::Contains("expected a non-negative number"));
  // A key the filter has no per-DOF use for, and a filter that takes none.
  setup.parameters = {{"init_var_zpp", {{dofs[0], 1.0}}}};
  CHECK_THROWS_WITH(e.initialize(setup), Catch::Contains("init_var_zpp") && Catch::Contains("accepted for init_var_z"));
  mbobs::filters::Cekf c;
  setup.parameters = {{"init_var_z", {{dofs[0], 1.0}}}};
  CHECK_THROWS_WITH(c.initialize(setup), Catch::Contains("init_var_z") && Catch::Contains("no per-DOF values"));
}
