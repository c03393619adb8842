// The words of the filter's enumerated keys (filter.architecture, .states,
// .discretization, .gravity_gradient, .bias_model, .consider, .integration,
// .aiding.stationary.detection): one table per key, read by the loader
// (filter_config.cpp, vehicle_config.cpp, through choose()), printed by `navmc
// check` (effective.cpp) and quoted by the lint and the checks, so a word is
// spelled in one place.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "config/node.hpp"
#include "engine/scenario.hpp"
#include "nav/filter/ins_gnss_filter.hpp"

namespace navmc::app::words {

template <class E>
struct Word {
  E value;
  std::string_view text;
};

inline constexpr Word<nav::Architecture> kArchitecture[] = {{nav::Architecture::closed_loop, "closed_loop"},
                                                            {nav::Architecture::open_loop, "open_loop"}};
inline constexpr Word<nav::StateSet> kStates[] = {{nav::StateSet::biases, "biases"},
                                                  {nav::StateSet::scale_factors, "scale_factors"},
                                                  {nav::StateSet::cross_couplings, "cross_couplings"},
                                                  {nav::StateSet::g_sensitivity, "g_sensitivity"}};
/// The eq. (4) terms a filter.consider list names (nav::SensorTerms).
inline constexpr Word<unsigned> kConsiderTerms[] = {{nav::kScaleFactorTerms, "scale_factors"},
                                                    {nav::kCrossCouplingTerms, "cross_couplings"},
                                                    {nav::kGSensitivityTerms, "g_sensitivity"}};
inline constexpr Word<nav::Discretization> kDiscretization[] = {{nav::Discretization::first_order, "first_order"},
                                                                {nav::Discretization::trapezoidal, "trapezoidal"},
                                                                {nav::Discretization::van_loan, "van_loan"}};
inline constexpr Word<nav::GravityGradient> kGravityGradient[] = {{nav::GravityGradient::full, "full"},
                                                                  {nav::GravityGradient::radial, "radial"}};
inline constexpr Word<nav::BiasModel> kBiasModel[] = {{nav::BiasModel::random_walk, "random_walk"},
                                                      {nav::BiasModel::gauss_markov, "gauss_markov"}};
inline constexpr Word<nav::Integration> kIntegration[] = {{nav::Integration::loosely_coupled, "loosely_coupled"},
                                                          {nav::Integration::tightly_coupled, "tightly_coupled"}};
inline constexpr Word<engine::StationaryDetection> kStationaryDetection[] = {
    {engine::StationaryDetection::scenario, "scenario"}, {engine::StationaryDetection::imu, "imu"}};

/// The word of a value (every value of the enums above has one).
template <class E, std::size_t K>
constexpr std::string_view text_of(E value, const Word<E> (&table)[K]) {
  for (const Word<E>& w : table)
    if (w.value == value) return w.text;
  return {};
}
inline std::string_view text_of(nav::Architecture v) { return text_of(v, kArchitecture); }
inline std::string_view text_of(nav::StateSet v) { return text_of(v, kStates); }
inline std::string_view text_of(nav::Discretization v) { return text_of(v, kDiscretization); }
inline std::string_view text_of(nav::GravityGradient v) { return text_of(v, kGravityGradient); }
inline std::string_view text_of(nav::BiasModel v) { return text_of(v, kBiasModel); }
inline std::string_view text_of(nav::Integration v) { return text_of(v, kIntegration); }
inline std::string_view text_of(engine::StationaryDetection v) { return text_of(v, kStationaryDetection); }

/// The value of an enumerated key from its table of words; any other word is
/// a ConfigError that lists the choices.
template <class E, std::size_t K>
E choose(const Node& n, const Word<E> (&table)[K]) {
  std::vector<std::string_view> texts;
  for (const Word<E>& w : table) texts.push_back(w.text);
  const std::string s = n.choice(texts);
  for (const Word<E>& w : table)
    if (s == w.text) return w.value;
  return table[0].value;  // not reached: choice() accepts only the words of the table
}
/// A consider list as YAML: "[scale_factors, cross_couplings]", "[]" when empty.
inline std::string consider_text(unsigned terms) {
  std::string out = "[";
  for (const Word<unsigned>& w : kConsiderTerms)
    if (terms & w.value) {
      if (out.size() > 1) out += ", ";
      out += w.text;
    }
  return out + "]";
}

}  // namespace navmc::app::words
