#include "bestpick/quality/generate_options.hpp"

#include <cmath>

#include "bestpick/core/error.hpp"
#include "bestpick/core/units.hpp"
#include "core/constants_internal.hpp"

namespace bestpick::quality {
namespace {

double Number(const ParameterValue& v) { return std::get<double>(v); }
const std::string& Text(const ParameterValue& v) { return std::get<std::string>(v); }

EpsilonMethod ParseEpsilonMethod(const std::string& name) {
  return name == "qhull" ? EpsilonMethod::kQhull : EpsilonMethod::kFast;
}

// The members, as (read, write) pairs of plain functions for the table.
#define BESTPICK_NUMBER_MEMBER(member)                                         \
  [](const GenerateOptions& o) -> ParameterValue { return double(o.member); }, \
      [](GenerateOptions& o, const ParameterValue& v) { o.member = decltype(o.member)(Number(v)); }

std::vector<GenerateParameter> MakeTable() {
  using K = ParameterKind;
  std::vector<GenerateParameter> t;
  // Recorded, in the grasp file's order.
  t.push_back({"step", "step", K::kLength, 1e-4, 1.0, "", {}, "grid step Δd", true, BESTPICK_NUMBER_MEMBER(step)});
  t.push_back({"epsilon",
               "epsilon",
               K::kLength,
               0.0,
               0.1,
               "",
               {},
               "soft-finger tolerance ε",
               true,
               BESTPICK_NUMBER_MEMBER(epsilon)});
  t.push_back({"contact_spacing",
               "contact_spacing",
               K::kLength,
               1e-4,
               1.0,
               "the section's ends",
               {},
               "sample contacts this far apart",
               true,
               BESTPICK_NUMBER_MEMBER(contact_spacing)});
  t.push_back(
      {"contact_model",
       "contact_model",
       K::kChoice,
       0,
       0,
       "",
       {"plane", "pad"},
       "where the fingers touch: plane (the paper's: the part's section by the plane of the pads' centre "
       "lines) or pad (anywhere on the finger pads, as a real gripper)",
       true,
       [](const GenerateOptions& o) -> ParameterValue { return std::string(ContactModelName(o.contact_model)); },
       [](GenerateOptions& o, const ParameterValue& v) { o.contact_model = ParseContactModel(Text(v)); }});
  t.push_back(
      {"gamma", "gamma", K::kNumber, 1.0, 100.0, "", {}, "γ of Q = q^γ·r", true, BESTPICK_NUMBER_MEMBER(gamma)});
  t.push_back({"mu", "mu", K::kNumber, 0.0, 10.0, "", {}, "friction coefficient μ", true, BESTPICK_NUMBER_MEMBER(mu)});
  t.push_back({"cone_edges",
               "edges",
               K::kInteger,
               3,
               32,
               "",
               {},
               "friction cone edges",
               true,
               BESTPICK_NUMBER_MEMBER(cone_edges)});
  t.push_back({"s_min_factor",
               "s_min_factor",
               K::kNumber,
               1e-9,
               1.0,
               "",
               {},
               "s_min = factor × the median q of the stable samples (the floor of r's standard deviation)",
               true,
               BESTPICK_NUMBER_MEMBER(s_min_factor)});
  // How to compute: not recorded as such (the grid's Δθ, Δφ are).
  t.push_back({"angle_step",
               "angle_step",
               K::kAngle,
               0.0,
               kPi,
               "automatic",
               {},
               "nominal Δθ = Δφ in radians (0: Δd / r_avg, the paper's rule)",
               false,
               BESTPICK_NUMBER_MEMBER(angle_step)});
  t.push_back(
      {"wireframe_method",
       "wireframe_method",
       K::kChoice,
       0,
       0,
       "",
       {"auto", "curve", "plate", "ring"},
       "without a wire-frame: how to make it (auto: from the part's shape)",
       false,
       [](const GenerateOptions& o) -> ParameterValue {
         return std::string(mesh::WireframeMethodName(o.wireframe_method));
       },
       [](GenerateOptions& o, const ParameterValue& v) { o.wireframe_method = mesh::ParseWireframeMethod(Text(v)); }});
  t.push_back({"method",
               "method",
               K::kChoice,
               0,
               0,
               "",
               {"fast", "qhull"},
               "the epsilon quality's implementation",
               false,
               [](const GenerateOptions& o) -> ParameterValue {
                 return std::string(o.method == EpsilonMethod::kQhull ? "qhull" : "fast");
               },
               [](GenerateOptions& o, const ParameterValue& v) { o.method = ParseEpsilonMethod(Text(v)); }});
  return t;
}

#undef BESTPICK_NUMBER_MEMBER

std::string FormatNumber(double x, ParameterKind kind) {
  if (kind == ParameterKind::kLength) return FormatLength(x);
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

std::string Describe(const ParameterValue& value, ParameterKind kind) {
  if (std::holds_alternative<std::string>(value)) return "\"" + Text(value) + "\"";
  return std::isfinite(Number(value)) ? FormatNumber(Number(value), kind) : std::to_string(Number(value));
}

}  // namespace

const char* ContactModelName(ContactModel model) { return model == ContactModel::kPad ? "pad" : "plane"; }

ContactModel ParseContactModel(const std::string& name) {
  if (name == "plane") return ContactModel::kPlane;
  if (name == "pad") return ContactModel::kPad;
  throw InputError("contact model: expected 'plane' or 'pad', got '" + name + "'");
}

bool GenerateParameter::Accepts(const ParameterValue& value) const {
  if (kind == ParameterKind::kChoice) {
    if (!std::holds_alternative<std::string>(value)) return false;
    for (const std::string& c : choices)
      if (c == Text(value)) return true;
    return false;
  }
  if (!std::holds_alternative<double>(value)) return false;
  const double x = Number(value);
  if (!std::isfinite(x)) return false;
  if (kind == ParameterKind::kInteger && x != std::floor(x)) return false;
  return (x >= low && x <= high) || (x == 0 && !zero_means.empty());
}

std::string GenerateParameter::Expected() const {
  std::string text;
  if (kind == ParameterKind::kChoice) {
    for (size_t i = 0; i < choices.size(); ++i)
      text += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + ("\"" + choices[i] + "\"");
    return text;
  }
  if (kind == ParameterKind::kInteger)
    text = "an integer in " + FormatNumber(low, kind) + ".." + FormatNumber(high, kind);
  else
    text = FormatNumber(low, kind) + " to " + FormatNumber(high, kind) + (kind == ParameterKind::kAngle ? " rad" : "");
  if (!zero_means.empty()) text += ", or 0 (" + zero_means + ")";
  return text;
}

ParameterValue GenerateParameter::Get(const GenerateOptions& options) const { return read(options); }

void GenerateParameter::Set(GenerateOptions& options, const ParameterValue& value) const {
  if (!Accepts(value)) throw InputError(keyword + ": expected " + Expected() + ", got " + Describe(value, kind));
  write(options, value);
}

const std::vector<GenerateParameter>& GenerateParameters() {
  static const std::vector<GenerateParameter> table = MakeTable();
  return table;
}

const GenerateParameter& FindGenerateParameter(const std::string& name_or_keyword) {
  std::string known;
  for (const GenerateParameter& p : GenerateParameters()) {
    if (p.name == name_or_keyword || p.keyword == name_or_keyword) return p;
    known += (known.empty() ? "" : ", ") + p.keyword;
  }
  throw InputError("'" + name_or_keyword + "': no such generation parameter (expected one of " + known + ")");
}

void CheckGenerateOptions(const GenerateOptions& options) {
  for (const GenerateParameter& p : GenerateParameters()) {
    const ParameterValue value = p.Get(options);
    if (!p.Accepts(value))
      throw InputError(p.keyword + ": expected " + p.Expected() + ", got " + Describe(value, p.kind));
  }
}

}  // namespace bestpick::quality
