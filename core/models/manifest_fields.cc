#include "core/models/manifest_fields.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "absl/strings/str_cat.h"

namespace vts::models {
namespace {

using Json = nlohmann::json;

absl::Status Wrong(absl::string_view path, const Json& v, absl::string_view rule) {
  return absl::InvalidArgumentError(
      absl::StrCat(path, " is ", DescribeJson(v), "; must be ", rule));
}

absl::Status Missing(absl::string_view path, absl::string_view rule) {
  return absl::InvalidArgumentError(absl::StrCat(path, " is missing; must be ", rule));
}

std::string IntRule(int64_t min, int64_t max) {
  return absl::StrCat("an integer in [", min, ", ", max, "]");
}

std::string NumberRule(double min, double max) {
  if (min == -kFloatMax && max == kFloatMax) return "a finite number";
  return absl::StrCat("a number in [", min, ", ", max, "]");
}

}  // namespace

absl::StatusOr<Json> ParseManifest(const std::string& file) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  if (ec || !in) return absl::NotFoundError(absl::StrCat(file, " cannot be read"));
  if (size > kMaxManifestBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(file, " has ", size, " bytes; must have at most ", kMaxManifestBytes));
  }
  const std::string text(std::istreambuf_iterator<char>(in), {});
  // The parser itself is iterative; the depth bound keeps what comes after (copies, dumps) from
  // recursing without end.
  bool too_deep = false;
  const Json::parser_callback_t depth_check = [&too_deep](int depth, Json::parse_event_t,
                                                          Json&) {
    if (depth > kMaxManifestDepth) too_deep = true;
    return !too_deep;
  };
  Json m = Json::parse(text, depth_check, /*allow_exceptions=*/false);
  if (too_deep) {
    return absl::InvalidArgumentError(
        absl::StrCat(file, " nests deeper than ", kMaxManifestDepth, " levels"));
  }
  if (m.is_discarded()) return absl::DataLossError(absl::StrCat(file, " is not valid JSON"));
  if (!m.is_object()) {
    return absl::DataLossError(absl::StrCat(file, " is ", DescribeJson(m), ", not a JSON object"));
  }
  return m;
}

std::string DescribeJson(const Json& v) {
  constexpr size_t kCut = 40;
  switch (v.type()) {
    case Json::value_t::string: {
      const std::string& s = v.get_ref<const std::string&>();
      const Json cut = s.substr(0, kCut);
      return absl::StrCat(cut.dump(-1, ' ', false, Json::error_handler_t::replace),
                          s.size() > kCut ? "..." : "");
    }
    case Json::value_t::number_float: {
      const double d = v.get<double>();
      return std::isfinite(d) ? v.dump() : absl::StrCat(d);  // dump() writes NaN as null
    }
    case Json::value_t::array:
      return absl::StrCat("an array of ", v.size());
    case Json::value_t::object:
      return "an object";
    case Json::value_t::binary:
      return "binary data";
    case Json::value_t::discarded:
      return "nothing";
    default:  // null, boolean, integers
      return v.dump();
  }
}

absl::StatusOr<std::string> JsonString(const Json& v, absl::string_view path) {
  if (!v.is_string()) return Wrong(path, v, "a string");
  return v.get<std::string>();
}

absl::StatusOr<bool> JsonBool(const Json& v, absl::string_view path) {
  if (!v.is_boolean()) return Wrong(path, v, "true or false");
  return v.get<bool>();
}

absl::StatusOr<int64_t> JsonInt(const Json& v, absl::string_view path, int64_t min, int64_t max) {
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (max >= 0 && u <= static_cast<uint64_t>(max) && static_cast<int64_t>(u) >= min) {
      return static_cast<int64_t>(u);
    }
  } else if (v.is_number_integer()) {
    const int64_t i = v.get<int64_t>();
    if (i >= min && i <= max) return i;
  }
  return Wrong(path, v, IntRule(min, max));
}

absl::StatusOr<double> JsonNumber(const Json& v, absl::string_view path, double min, double max) {
  if (v.is_number()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d >= min && d <= max) return d;
  }
  return Wrong(path, v, NumberRule(min, max));
}

absl::StatusOr<ManifestObject> ManifestObject::Of(const Json& j, std::string path) {
  if (!j.is_object()) return Wrong(path.empty() ? "the manifest" : path, j, "an object");
  return ManifestObject(&j, std::move(path));
}

std::string ManifestObject::PathOf(absl::string_view key) const {
  return path_.empty() ? std::string(key) : absl::StrCat(path_, ".", key);
}

const Json* ManifestObject::Find(absl::string_view key) const {
  const auto it = json_->find(std::string(key));
  return it == json_->end() ? nullptr : &*it;
}

absl::StatusOr<std::string> ManifestObject::String(absl::string_view key) const {
  const Json* v = Find(key);
  if (v == nullptr) return Missing(PathOf(key), "a string");
  return JsonString(*v, PathOf(key));
}

absl::StatusOr<bool> ManifestObject::Bool(absl::string_view key) const {
  const Json* v = Find(key);
  if (v == nullptr) return Missing(PathOf(key), "true or false");
  return JsonBool(*v, PathOf(key));
}

absl::StatusOr<int64_t> ManifestObject::Int(absl::string_view key, int64_t min, int64_t max) const {
  const Json* v = Find(key);
  if (v == nullptr) return Missing(PathOf(key), IntRule(min, max));
  return JsonInt(*v, PathOf(key), min, max);
}

absl::StatusOr<ManifestObject> ManifestObject::Object(absl::string_view key) const {
  const Json* v = Find(key);
  if (v == nullptr) return Missing(PathOf(key), "an object");
  return Of(*v, PathOf(key));
}

absl::StatusOr<std::vector<int64_t>> ManifestObject::IntArray(absl::string_view key,
                                                              size_t min_size, size_t max_size,
                                                              int64_t min, int64_t max) const {
  const std::string path = PathOf(key);
  const std::string rule =
      min_size == max_size
          ? absl::StrCat("an array of ", min_size, " integers in [", min, ", ", max, "]")
          : absl::StrCat("an array of ", min_size, " to ", max_size, " integers in [", min, ", ",
                         max, "]");
  const Json* v = Find(key);
  if (v == nullptr) return Missing(path, rule);
  if (!v->is_array() || v->size() < min_size || v->size() > max_size) return Wrong(path, *v, rule);
  std::vector<int64_t> out;
  for (size_t i = 0; i < v->size(); ++i) {
    absl::StatusOr<int64_t> x = JsonInt((*v)[i], absl::StrCat(path, "[", i, "]"), min, max);
    if (!x.ok()) return x.status();
    out.push_back(*x);
  }
  return out;
}

absl::StatusOr<std::vector<double>> ManifestObject::NumberArray(absl::string_view key, size_t size,
                                                                double min, double max) const {
  const std::string path = PathOf(key);
  const std::string rule =
      min == -kFloatMax && max == kFloatMax
          ? absl::StrCat("an array of ", size, " finite numbers")
          : absl::StrCat("an array of ", size, " numbers in [", min, ", ", max, "]");
  const Json* v = Find(key);
  if (v == nullptr) return Missing(path, rule);
  if (!v->is_array() || v->size() != size) return Wrong(path, *v, rule);
  std::vector<double> out;
  for (size_t i = 0; i < size; ++i) {
    absl::StatusOr<double> x = JsonNumber((*v)[i], absl::StrCat(path, "[", i, "]"), min, max);
    if (!x.ok()) return x.status();
    out.push_back(*x);
  }
  return out;
}

absl::StatusOr<std::string> ManifestObject::OptionalString(absl::string_view key,
                                                           std::string fallback) const {
  const Json* v = Find(key);
  if (v == nullptr) return fallback;
  return JsonString(*v, PathOf(key));
}

absl::StatusOr<bool> ManifestObject::OptionalBool(absl::string_view key, bool fallback) const {
  const Json* v = Find(key);
  if (v == nullptr) return fallback;
  return JsonBool(*v, PathOf(key));
}

}  // namespace vts::models
