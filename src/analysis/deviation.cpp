#include "resotherm/analysis/deviation.hpp"

namespace resotherm::analysis {

std::string_view name(Statistic stat) noexcept {
  switch (stat) {
    case Statistic::adev: return "adev";
    case Statistic::oadev: return "oadev";
    case Statistic::mdev: return "mdev";
    case Statistic::hdev: return "hdev";
    case Statistic::tdev: return "tdev";
    case Statistic::ohdev: return "ohdev";
    case Statistic::pdev: return "pdev";
    case Statistic::mtie: return "mtie";
    case Statistic::tierms: return "tierms";
    case Statistic::totdev: return "totdev";
    case Statistic::mtotdev: return "mtotdev";
    case Statistic::ttotdev: return "ttotdev";
    case Statistic::htotdev: return "htotdev";
    case Statistic::theo1: return "theo1";
    case Statistic::gradev: return "gradev";
  }
  return "?";
}

}  // namespace resotherm::analysis
