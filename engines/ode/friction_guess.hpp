// The guess of a step's friction from the step before (`guess_friction`): per friction axis of
// a point, a row without bounds, no row (the bound's force applied) or a bounded row
// (friction_guess.cpp says why it is exact when its check passes).
#pragma once

namespace ff::ode {

/// A friction axis's guess: bounded (a row with its bound), free (a row without bounds: its
/// friction was inside its bound), or at its bound in the + or − direction (no row; applied).
inline constexpr signed char kBounded = 0, kFree = 1, kAtPlus = 2, kAtMinus = 3;

/// A fixed axis's friction, as the sign of its bound along the axis (0: the axis has a row).
inline double fixed_sign(signed char g) { return g == kAtPlus ? 1.0 : g == kAtMinus ? -1.0 : 0.0; }

}  // namespace ff::ode
