#pragma once
/// errorEKF's parameters, declared once (mbobs/parameters.hpp): ErrorEkfOptions::read reads
/// against this table and the plugin's descriptor describes it. docs/filters.md explains each.
#include "noise_declarations.hpp"

namespace mbobs::filters {

inline constexpr auto kErrorEkfParameters = joined(kDofStateNoiseDeclarations, std::to_array<ParameterDeclaration>({
    {"formulation", PT::choice, "", "\"ali3p\"", "ali3p|matrixr",
     "the prediction: ALI3-P (index-3 augmented Lagrangian with projections) or matrix R + trapezoidal"},
    {"penalty", PT::positive, "1", "1000000000.0", "", "ALI3-P's penalty alpha (only with formulation ali3p)"},
    {"correction", PT::choice, "", "\"first_order\"", "first_order|projected|position_problem",
     "how the error estimate corrects q: q += R dz; the same plus one Newton step onto the constraints; "
     "or z += dz and the position problem (for large corrections such as GPS fixes)"},
    {"linear_solver", PT::choice, "", "\"auto\"", "auto|dense|sparse",
     "the linear algebra of ALI3-P's tangent matrix and of the kinematics (auto: sparse from 7 coordinates)"},
    {"sparse_tangent", PT::choice, "", "\"auto\"", "auto|cholesky|lu",
     "on the sparse path, how ALI3-P's tangent matrix is factorized (only with formulation ali3p)"},
    {"update", PT::choice, "", "\"batch\"", "batch|sequential",
     "one Cholesky of S, or one scalar reading at a time"},
    {"start_acceleration", PT::choice, "", "\"zero\"", "zero|given",
     "the first ALI3-P step assumes zero acceleration before it (the reference), or starts from the initial estimate's"},
    {"acceleration_jacobian", PT::choice, "", "\"kinematic\"", "kinematic|dynamic",
     "whether an acceleration reading sees the error state through kinematics only, or also through the forces"},
    {"transition", PT::choice, "", "\"kinematic\"", "kinematic|dynamic|exact",
     "the transition matrix: F = [I dt*I; 0 I], the model linearised at the predicted state, or the exact "
     "matrix-R Jacobian at the previous corrected estimate (errorEKF_EJ)"},
    {"sensitivity_refresh_steps", PT::integer, "steps", "1", "≥ 1",
     "evaluate the dynamic linearisation every n-th step with readings (with transition dynamic or "
     "quasi_static_dofs only)"},
    {"linearisation_refresh_steps", PT::integer, "steps", "1", "≥ 1",
     "re-evaluate the rows of H that need the linearisation once they are n steps old (above 1 only with "
     "correction position_problem)"},
    {"quasi_static_dofs", PT::names, "", "[]", "of the model's DOFs",
     "estimated DOFs whose corrections also move the excluded DOFs to their quasi-static response"},
    {"excluded_dofs", PT::names, "", "[]", "of the model's DOFs",
     "DOFs whose errors are not estimated (they follow the dynamics)"},
    {"acceleration_kinematic_dofs", PT::names, "", "[]", "of the model's DOFs",
     "DOFs without the dynamic position term in the acceleration Jacobian"},
    {"heading_velocity", PT::object, "", "", "{\"angle\": DOF, \"velocity\": [DOF, DOF]}",
     "take the velocity errors of two DOFs in a frame that turns with an angle DOF"},
}));

}  // namespace mbobs::filters
