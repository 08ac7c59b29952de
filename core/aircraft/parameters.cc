#include "core/aircraft/parameters.h"

#include "core/common/error.h"
#include "core/common/suggest.h"

namespace aerosens {

std::optional<int> ParamFromName(std::string_view name) {
  for (int i = 0; i < kNumParams; ++i) {
    if (kParamNames[static_cast<std::size_t>(i)] == name) return i;
  }
  return std::nullopt;
}

std::string ParamNameList() {
  std::string list;
  for (const auto& n : kParamNames) {
    if (!list.empty()) list += ", ";
    list += n;
  }
  return list;
}

int ParamFromNameOrThrow(std::string_view name, const std::string& context) {
  if (auto i = ParamFromName(name)) return *i;
  std::vector<std::string> names;
  for (const auto& n : kParamNames) names.emplace_back(n);
  throw InputError(context + (context.empty() ? "" : ": ") + "unknown coefficient '" +
                   std::string(name) + "'" + DidYouMean(name, names) +
                   "; valid names: " + ParamNameList());
}

std::vector<std::string> AeroCoefficientNames(ModelForm form) {
  std::vector<std::string> names;
  for (int i = 0; i < kNumAeroCoefficients; ++i) {
    if (ParamUsedInForm(i, form)) names.emplace_back(kParamNames[static_cast<std::size_t>(i)]);
  }
  return names;
}

}  // namespace aerosens
