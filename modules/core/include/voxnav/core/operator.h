#pragma once
/// \file operator.h
/// \brief The one contract every voxnav operator follows (PCL's lifecycle, OpenVDB's free
///        functions), and the owned-or-borrowed input holder it uses.
///
/// The operators: NavigableSpace, ConnectedComponents (through GridOperator), DistanceField,
/// RoutePlanner (navigation), ThreeClassCarver (carving), ScanRegistration (registration),
/// BoxScriptBuilder, FloorplanBuilder (builders), ScanSimulator (simulation). Each one:
///
///  1. derives from Operator and overrides `className()` ("NavigableSpace"); every error it
///     throws starts with that name;
///  2. declares `Ptr` and `ConstPtr` (std::shared_ptr to the class and to the const class);
///  3. takes each input through `setInput*` in two forms: a `std::shared_ptr<const T>` (the
///     operator shares ownership) and a borrowed `const T&` (the caller keeps the object alive and
///     unchanged until compute returns; the `const T&&` overload is deleted so that a temporary
///     cannot be borrowed). No do-nothing deleters are needed to pass an object one owns;
///  4. has setters that only store. Inputs and parameters are checked in one place, `validate()`,
///     which compute calls before any work: a missing input throws std::logic_error
///     ("<Class>: no input ...; call setInput...() first", fail()), a parameter out of range
///     std::invalid_argument ("<Class>: parameter '<name>' <why, with the value and the allowed
///     range>", badParameter()). Errors found in the data while computing (an exit far from any
///     floor, a bad file) keep their own messages, still naming the class;
///  5. `compute(Result&)` overwrites its output completely: calling it twice on the same output
///     gives what one call gives. Accumulating behaviour has an explicit name
///     (ThreeClassCarver::addScans). Two operators take a per-call argument instead:
///     ScanSimulator::simulate(station, result) and RoutePlanner's queries route(from),
///     routes(from), randomSources(count, seed), which validate first like compute;
///  6. does its work in a documented free function where that is natural (findFloorCandidates and
///     labelRunComponents, labelComponents, computeDistanceField, planRoute and
///     randomRouteSources, carveScan, evaluateBoxScript + rasterizeBoxes, buildFloorplanModel,
///     simulateScan, voxelDownsample), so that tests and other modules can call the algorithm
///     without the object; the class adds the state (inputs, parameters, defaults) and the
///     validation.
///
/// \code
///   voxnav::NavigableSpace nav;     // parameters have sensible defaults
///   nav.setInputGrid(model);        // borrowed (or a shared_ptr); or setInputCloud(points, voxelSize)
///   nav.setActor(Actor::pedestrian());
///   NavigableSpaceResult result;
///   nav.compute(result);            // validates, then runs; throws naming the class on misuse
/// \endcode

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

namespace voxnav {

/// An input of an operator: either shared (the holder keeps a std::shared_ptr) or borrowed (a
/// plain pointer to an object the caller keeps alive while the operator uses it). Copying the
/// holder copies the share or the borrow.
template <class T>
class InputPtr {
 public:
  InputPtr() = default;

  /// Shares ownership of `object` (null: no input).
  void share(std::shared_ptr<const T> object) {
    object_ = object.get();
    owner_ = std::move(object);
  }
  /// Borrows `object`: the caller keeps it alive and unchanged until the operator is done with it.
  void borrow(const T& object) {
    owner_.reset();
    object_ = &object;
  }
  /// No input.
  void reset() {
    owner_.reset();
    object_ = nullptr;
  }

  [[nodiscard]] explicit operator bool() const { return object_ != nullptr; }
  [[nodiscard]] const T* get() const { return object_; }
  [[nodiscard]] const T& operator*() const { return *object_; }
  [[nodiscard]] const T* operator->() const { return object_; }
  /// True when the input is shared, false when borrowed or empty.
  [[nodiscard]] bool owned() const { return owner_ != nullptr; }

 private:
  std::shared_ptr<const T> owner_;
  const T* object_ = nullptr;
};

/// The base of every operator: the class name and the two kinds of error that name it.
class Operator {
 public:
  virtual ~Operator() = default;

  /// The class name used in error messages ("NavigableSpace").
  [[nodiscard]] virtual const char* className() const = 0;

 protected:
  Operator() = default;
  Operator(const Operator&) = default;
  Operator(Operator&&) = default;
  Operator& operator=(const Operator&) = default;
  Operator& operator=(Operator&&) = default;

  /// Misuse (a missing input, an inconsistent call): throws std::logic_error("<Class>: <message>").
  [[noreturn]] void fail(const std::string& message) const {
    throw std::logic_error(std::string(className()) + ": " + message);
  }
  /// A parameter out of range: throws
  /// std::invalid_argument("<Class>: parameter '<name>' <why>"), e.g.
  /// "ThreeClassCarver: parameter 'voxelSize' must be > 0 m, got -1".
  [[noreturn]] void badParameter(const std::string& name, const std::string& why) const {
    throw std::invalid_argument(std::string(className()) + ": parameter '" + name + "' " + why);
  }
  /// Other bad input found while validating or computing (not a parameter): throws
  /// std::invalid_argument("<Class>: <message>").
  [[noreturn]] void badInput(const std::string& message) const {
    throw std::invalid_argument(std::string(className()) + ": " + message);
  }
  /// A number as messages show it (printf %g: "0.05", "-1", "nan", "inf").
  [[nodiscard]] static std::string number(double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", value);
    return buf;
  }
};

}  // namespace voxnav
