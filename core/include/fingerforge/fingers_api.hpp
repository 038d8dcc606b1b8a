// The finger-generator plugin interface (C++17): a parametrization turns a parameter vector
// and the scenario into a finger pair. A generator declares its parameters (name, unit,
// bounds, default, whether the optimizer may vary it); core resolves the values the user or
// the optimizer gives against them and calls generate().
//
// A parameter vector that gives no valid finger (outside bounds, a wall thinner than the
// printable minimum, an imprint that cuts through the finger, a script that fails) is refused
// by throwing InvalidDesign: the optimizer scores it Q = 0 and keeps the reason. Any other
// exception is a bug or an environment problem and stops the run.
#pragma once
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingerforge/error.hpp"
#include "fingerforge/fingers.hpp"
#include "fingerforge/mesh.hpp"
#include "fingerforge/scenario.hpp"

namespace ff {

/// A design the generator cannot make. what() says which parameter or which check and why.
/// An InputError, so that the CLI reports it as bad input (exit 2).
class InvalidDesign : public InputError {
 public:
  using InputError::InputError;
};

/// Parameter values keyed by name, in each parameter's own unit (mm, deg, or none).
using ParamValues = std::map<std::string, double>;

/// What a generator gets: the scenario, its object mesh (m, object frame, closed) and values
/// for every declared parameter (already checked against the bounds by core).
struct FingerRequest {
  const Scenario* scenario = nullptr;
  const TriMesh* object = nullptr;
  ParamValues values;
};

class FingerGenerator {
 public:
  virtual ~FingerGenerator() = default;
  /// The parameters this method offers for this scenario, with defaults and bounds. Scenario
  /// entries under fingers.<method>.parameters override defaults and bounds by name.
  virtual std::vector<ParamSpec> parameters(const Scenario& s) const = 0;
  /// Makes the pair. Throws InvalidDesign for a design that cannot be made.
  virtual FingerPair generate(const FingerRequest& request) const = 0;
};

}  // namespace ff
