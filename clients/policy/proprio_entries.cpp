#include "clients/policy/proprio_entries.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "sim/kitchen_env.h"

namespace uvd::policy {

std::vector<int> proprio_entries(const std::string& text) {
  const std::vector<std::string>& names = sim::proprio_fields();
  std::vector<int> entries;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    if (item.empty())
      throw std::invalid_argument("--proprio-ignore: empty entry in '" + text + "'");
    const auto named = std::find(names.begin(), names.end(), item);
    int entry = -1;
    if (named != names.end()) {
      entry = static_cast<int>(named - names.begin());
    } else if (item.find_first_not_of("0123456789") == std::string::npos && item.size() <= 6) {
      entry = std::stoi(item);
    } else {
      std::string known;
      for (const std::string& name : names) known += (known.empty() ? "" : " ") + name;
      throw std::invalid_argument("--proprio-ignore: '" + item +
                                  "' is neither a 0-based index nor an entry of the sim's "
                                  "proprioception (" +
                                  known + ")");
    }
    if (std::find(entries.begin(), entries.end(), entry) != entries.end())
      throw std::invalid_argument("--proprio-ignore: '" + item + "' is given twice");
    entries.push_back(entry);
  }
  return entries;
}

}  // namespace uvd::policy
