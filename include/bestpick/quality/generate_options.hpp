#pragma once
/// \file
/// The grasp-generation parameters, described once. GenerateOptions holds them; GraspParameters (what a
/// grasp file records) shares the recorded ones by inheriting GenerationParameters. GenerateParameters() is the one
/// description of every parameter (name, range, meaning of 0, choices, help) from which the checks, the grasp
/// file's "parameters" object, the Python class GenerateOptions and the CLI's options are made.

#include <string>
#include <variant>
#include <vector>

#include "bestpick/mesh/auto_wireframe.hpp"
#include "bestpick/quality/epsilon.hpp"

namespace bestpick::quality {

/// Where the fingers touch the part (docs/concepts.md, "The offline stage: the grasp set").
enum class ContactModel {
  kPlane,  ///< the paper's: the section of the part by the plane Ψ_g (z = 0 of g), each pad a line
  kPad,    ///< beyond the paper: the part's extreme points along ±x anywhere in the pads' footprint (|y| <= b/2,
           ///< from the fingertip z = +tip back along the finger length L), within ε
};

/// "plane" or "pad".
const char* ContactModelName(ContactModel model);
/// \throws InputError for a name other than "plane" or "pad"
ContactModel ParseContactModel(const std::string& name);

/// The parameters a grasp set records (its file's "parameters", with the derived values of GraspParameters).
struct GenerationParameters {
  double step = 0.003;           ///< Δd [m] (the robot's positional accuracy; 3 mm in the paper)
  double epsilon = 0.003;        ///< ε, soft-finger tolerance [m]
  double contact_spacing = 0.0;  ///< 0: contacts at section end points; else sampled this far apart [m]
  ContactModel contact_model = ContactModel::kPlane;  ///< the paper's plane Ψ_g, or the whole finger pads
  double gamma = 2.0;                                 ///< γ of Q = q̂^γ · r̂
  double mu = 0.5;                                    ///< friction coefficient
  int cone_edges = 8;                                 ///< friction cone edges
  double s_min_factor = 1e-3;                         ///< s_min = factor × median q of the stable samples
};

/// Options of GenerateGrasps() and EvaluateGrasps(): the recorded parameters and how to compute.
struct GenerateOptions : GenerationParameters {
  double angle_step = 0.0;  ///< nominal Δθ = Δφ [rad]; 0: Δd / r_avg (docs/concepts.md, "Symbols")
  mesh::WireframeMethod wireframe_method = mesh::WireframeMethod::kAuto;  ///< when no wire-frame is given
  EpsilonMethod method = EpsilonMethod::kFast;
};

/// A parameter's value: a number, or the name of a choice.
using ParameterValue = std::variant<double, std::string>;

enum class ParameterKind {
  kLength,   ///< metres (the CLI also reads "3mm", "0.3cm", ...)
  kAngle,    ///< radians
  kNumber,   ///< a real number
  kInteger,  ///< an integer
  kChoice,   ///< one of `choices`
};

/// One generation parameter as every front end shows it.
struct GenerateParameter {
  std::string name;     ///< the member, the grasp file's key and the Python attribute, e.g. "cone_edges"
  std::string keyword;  ///< the Python keyword and CLI flag (--keyword, '_' as '-'), e.g. "edges"
  ParameterKind kind;
  double low = 0, high = 0;          ///< the valid values, inclusive (numbers)
  std::string zero_means;            ///< non-empty: 0 is valid too and means this (e.g. "automatic: Δd / r_avg")
  std::vector<std::string> choices;  ///< kChoice
  std::string help;
  bool recorded = false;  ///< part of GenerationParameters (the grasp file keeps it)
  /// The member's accessors (Get() and Set() check; these do not).
  ParameterValue (*read)(const GenerateOptions&) = nullptr;
  void (*write)(GenerateOptions&, const ParameterValue&) = nullptr;

  ParameterValue Get(const GenerateOptions& options) const;
  /// \throws InputError "<keyword>: expected …, got …" for a value outside the range or the choices
  void Set(GenerateOptions& options, const ParameterValue& value) const;
  /// Whether a value is valid (the range, 0 when zero_means is set, one of the choices).
  bool Accepts(const ParameterValue& value) const;
  /// "0.1 mm to 1 m", "3 to 32", "'plane' or 'pad'", with "or 0 (…)" when zero_means is set.
  std::string Expected() const;
};

/// Every generation parameter, the recorded ones first in the grasp file's order.
const std::vector<GenerateParameter>& GenerateParameters();
/// The parameter of that name or keyword. \throws InputError naming the known ones otherwise
const GenerateParameter& FindGenerateParameter(const std::string& name_or_keyword);
/// \throws InputError naming the first parameter outside its range
void CheckGenerateOptions(const GenerateOptions& options);

}  // namespace bestpick::quality
