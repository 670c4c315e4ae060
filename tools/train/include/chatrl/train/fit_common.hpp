// SPDX-License-Identifier: MIT
// fit_common.hpp: what every `chat-train fit` model shares: validating a demonstration for fitting (rows,
// classes, the Q16.16 range of the export), rounding it to the Q16.16 grid the device sees, model names,
// check-vector selection and the generated header's preamble (STYLE.md section 7). Host-only.
#pragma once

#include "chatrl/train/demo.hpp"
#include "chatrl/train/error.hpp"
#include "chatrl/train/sha256.hpp"

#include <chatrl/model_format.hpp>

#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace chat_train {

inline constexpr const char* TOOL_VERSION = "0.1.0";

/// Raw Q16.16 of v, or false when v is outside [-32768, 32768 - 2^-16] after rounding (Fixed::from_double's
/// rounding: half away from zero).
inline bool to_q16(double v, std::int32_t& raw) {
  const double scaled = v * 65536.0;
  const double r = scaled >= 0 ? std::floor(scaled + 0.5) : -std::floor(-scaled + 0.5);
  if (!(r >= -2147483648.0 && r <= 2147483647.0)) return false;
  raw = static_cast<std::int32_t>(r);
  return true;
}

/// The demonstration as the device will see it: every feature rounded to Q16.16. Rejects an empty demo and
/// any value outside the export's range, naming its line and column.
struct FitData {
  Demo demo;                       ///< values already on the Q16.16 grid
  std::vector<std::int32_t> raw;   ///< rows x features, raw Q16.16
};

inline FitData prepare_fit_data(const std::string& path) {
  FitData f{read_demo(path), {}};
  Demo& d = f.demo;
  if (d.rows() == 0) throw Error(path, 1, 1, "no demonstration rows to fit");
  const std::size_t nf = d.num_features();
  f.raw.resize(d.x.size());
  for (std::size_t r = 0; r < d.rows(); ++r) {
    for (std::size_t j = 0; j < nf; ++j) {
      std::int32_t q = 0;
      const double v = d.x[r * nf + j];
      if (!to_q16(v, q))
        throw Error(path, d.line[r], r * nf + j < d.col.size() ? d.col[r * nf + j] : 1,
                    "value " + detail::format_double(v) + " of feature '" + d.feature_names[j] +
                        "' is outside the Q16.16 range of the export [-32768, 32767.99998]");
      f.raw[r * nf + j] = q;
      d.x[r * nf + j] = static_cast<double>(q) / 65536.0;
    }
  }
  return f;
}

/// The classes present, with the line of their first row; fitting needs at least two.
inline void require_two_classes(const Demo& d, const std::vector<int>& labels, const std::string& what) {
  std::set<int> seen(labels.begin(), labels.end());
  if (seen.size() < 2)
    throw Error(d.source, d.line.empty() ? 1 : d.line.front(), 1,
                "a single class (" + what + " " + std::to_string(labels.empty() ? 0 : labels.front()) +
                    " on every row): a confidence model needs at least two");
}

inline bool is_cpp_keyword(const std::string& s) {
  static const std::set<std::string> k = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
      "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr",
      "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete",
      "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
      "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register", "reinterpret_cast",
      "requires", "return", "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct",
      "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid", "typename",
      "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq"};
  return k.count(s) != 0;
}

/// What keeps `name` from naming a model ("" when nothing does): a model name must be a C++ identifier, not a
/// keyword, and not reserved (leading underscore, "__").
inline std::string model_name_problem(const std::string& name) {
  bool ok = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) != 0);
  for (char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_');
  if (!ok || name.find("__") != std::string::npos)
    return "is not a C++ identifier (letters, digits, '_'; starting with a letter)";
  if (is_cpp_keyword(name)) return "is a C++ keyword";
  return "";
}

inline void check_model_name(const std::string& name) {
  const std::string problem = model_name_problem(name);
  if (!problem.empty()) throw Error("--name '" + name + "' " + problem);
}

/// Rows used as check vectors: all rows, or `limit` evenly spaced ones (first and last included).
inline std::vector<std::size_t> check_rows(std::size_t rows, std::size_t limit) {
  std::vector<std::size_t> out;
  if (limit == 0 || limit >= rows) {
    for (std::size_t r = 0; r < rows; ++r) out.push_back(r);
    return out;
  }
  for (std::size_t i = 0; i < limit; ++i) out.push_back(limit == 1 ? 0 : i * (rows - 1) / (limit - 1));
  return out;
}

/// Raw Q1.30 of a probability in [0, 1], rounded to nearest.
inline std::int32_t confidence_raw(double p) {
  if (!(p > 0)) return 0;
  if (p >= 1) return chatrl::MODEL_CONFIDENCE_ONE_RAW;
  return static_cast<std::int32_t>(std::floor(p * 1073741824.0 + 0.5));
}

/// "%.9g" of a double, for comments only.
inline std::string comment_number(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

struct HeaderContext {
  std::string name, kind, input_path, input_sha256, command, options;
  std::int32_t threshold_raw = 0;
};

/// Comment block, include lines, namespace opening, FORMAT_VERSION, shapes and info.
inline std::string header_preamble(const HeaderContext& h, const Demo& d, const std::string& include,
                                   const std::string& summary) {
  std::string s;
  s += "// SPDX-License-Identifier: MIT\n";
  s += "// Generated by chat-train " + std::string(TOOL_VERSION) + " -- do not edit. Model '" + h.name + "' (" + h.kind +
       ") of " + h.input_path + " (sha256 " + h.input_sha256 + ").\n";
  s += "// Regenerate: " + h.command + "\n";
  s += "// Demonstration: domain=" + d.domain + ", " + std::to_string(d.rows()) + " rows, " +
       std::to_string(d.num_features()) + " features, " + std::to_string(d.num_actions) + " actions.\n";
  s += summary;
  s += "#pragma once\n\n";
  s += "#include <chatrl/" + include + ">\n";
  s += "#include <chatrl/model_format.hpp>\n\n";
  s += "#include <array>\n#include <cstddef>\n#include <cstdint>\n\n";
  s += "namespace chatrl::models::" + h.name + " {\n\n";
  s += "inline constexpr std::uint32_t FORMAT_VERSION = " + std::to_string(chatrl::MODEL_FORMAT_VERSION) + ";\n";
  s += "static_assert(FORMAT_VERSION == MODEL_FORMAT_VERSION, \"model format " +
       std::to_string(chatrl::MODEL_FORMAT_VERSION) + ": regenerate this header with a matching chat-train\");\n\n";
  s += "inline constexpr std::size_t NUM_FEATURES = " + std::to_string(d.num_features()) + ";\n";
  s += "inline constexpr std::size_t NUM_ACTIONS = " + std::to_string(d.num_actions) + ";\n";
  s += "inline constexpr char INPUT_SHA256[] = \"" + h.input_sha256 + "\";\n";
  s += "inline constexpr ModelInfo info = {ModelKind::" + h.kind + ", FORMAT_VERSION, NUM_FEATURES, NUM_ACTIONS, " +
       "MODEL_INPUT_FRAC_BITS, MODEL_CONFIDENCE_FRAC_BITS, " + std::to_string(h.threshold_raw) + ", \"" + h.name +
       "\", INPUT_SHA256, \"" + h.options + "\"};  // threshold " + comment_number(h.threshold_raw / 1073741824.0) +
       "\n";
  s += "static_assert(info.num_features == NUM_FEATURES && info.num_actions == NUM_ACTIONS, \"info matches the shape\");\n";
  s += "// Features: ";
  for (std::size_t j = 0; j < d.num_features(); ++j) s += (j ? ", " : "") + std::to_string(j) + " " + d.feature_names[j];
  s += "\n\n";
  return s;
}

/// Check vectors: the trainer's inputs (raw Q16.16), actions and confidences (raw Q1.30).
inline std::string header_checks(const FitData& f, const std::vector<std::size_t>& rows,
                                 const std::vector<std::size_t>& actions, const std::vector<double>& confidences) {
  const std::size_t nf = f.demo.num_features();
  std::string s = "// Check vectors: training rows, and the trainer's (double) answers for them.\n";
  s += "inline constexpr std::size_t NUM_CHECKS = " + std::to_string(rows.size()) + ";\n";
  s += "inline constexpr std::int32_t check_input_raw[NUM_CHECKS][NUM_FEATURES] = {\n";
  for (auto r : rows) {
    s += "    {";
    for (std::size_t j = 0; j < nf; ++j) s += (j ? ", " : "") + std::to_string(f.raw[r * nf + j]);
    s += "},  // line " + std::to_string(f.demo.line[r]) + "\n";
  }
  s += "};\ninline constexpr std::uint16_t check_action[NUM_CHECKS] = {";
  for (std::size_t i = 0; i < actions.size(); ++i) s += (i % 32 == 0 ? "\n    " : " ") + std::to_string(actions[i]) + ",";
  s += "\n};\ninline constexpr std::int32_t check_confidence_raw[NUM_CHECKS] = {";
  for (std::size_t i = 0; i < confidences.size(); ++i)
    s += (i % 8 == 0 ? "\n    " : " ") + std::to_string(confidence_raw(confidences[i])) + ",";
  s += "\n};\n";
  s += "static_assert(sizeof(check_action) / sizeof(check_action[0]) == NUM_CHECKS, \"one action per check\");\n";
  s += "static_assert([] {\n    for (auto a : check_action)\n      if (a >= NUM_ACTIONS) return false;\n    return true;\n"
       "  }(), \"check actions are action ids\");\n";
  return s;
}

inline std::string header_close(const std::string& name) { return "\n}  // namespace chatrl::models::" + name + "\n"; }

}  // namespace chat_train
