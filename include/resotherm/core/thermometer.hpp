#pragma once
// The resonator as a thermometer: f = k·T + f0, so T̂ = (f − f0)/k
// (seed paper eqs. (13)–(16)). The model has two other thermometers: a
// temperature sensor read directly, and none at all (the bias as a function
// of f − freq_ref_hz). Header-only, no allocation, no exceptions.
#include <optional>
#include <string_view>

namespace resotherm::core {

// What the thermometer variable x of the compensation is (docs/model-format.md).
enum class ThermometerKind {
  frequency,  // x = T̂ = (f − f0)/k, °C
  sensor,     // x = T_sensor, °C (a temperature column, a die sensor)
  none        // x = f − freq_ref_hz, Hz (no temperature reference)
};

// The kind's name in MODEL.json, the exporters and Python: "frequency",
// "sensor", "none".
constexpr const char* thermometer_kind_name(ThermometerKind kind) noexcept {
  switch (kind) {
    case ThermometerKind::frequency: return "frequency";
    case ThermometerKind::sensor: return "sensor";
    case ThermometerKind::none: return "none";
  }
  return "?";
}

// The kind a name names (thermometer_kind_name's inverse); nullopt for any other text.
constexpr std::optional<ThermometerKind> parse_thermometer_kind(std::string_view name) noexcept {
  for (ThermometerKind k : {ThermometerKind::frequency, ThermometerKind::sensor, ThermometerKind::none})
    if (name == thermometer_kind_name(k)) return k;
  return std::nullopt;
}

template <typename Scalar>
struct Thermometer {
  Scalar k_hz_per_c{};  // slope of the resonance frequency, Hz/°C (may be negative)
  Scalar f0_hz{};       // resonance frequency at 0 °C, Hz
  ThermometerKind kind = ThermometerKind::frequency;
  Scalar freq_ref_hz{};  // kind none: x = f − freq_ref_hz

  // Temperature the frequency implies, °C: eq. (16), T = (f − f0)/k.
  // Precondition: k_hz_per_c != 0 (validated where a model is built or read).
  constexpr Scalar temperature_c(Scalar freq_hz) const noexcept {
    return (freq_hz - f0_hz) / k_hz_per_c;
  }
  // Frequency at a temperature, Hz: eq. (13).
  constexpr Scalar frequency_hz(Scalar temp_c) const noexcept {
    return k_hz_per_c * temp_c + f0_hz;
  }
  // The thermometer variable x of the kind (°C, or Hz for kind none).
  constexpr Scalar variable(Scalar freq_hz, Scalar sensor_c) const noexcept {
    switch (kind) {
      case ThermometerKind::sensor: return sensor_c;
      case ThermometerKind::none: return freq_hz - freq_ref_hz;
      case ThermometerKind::frequency: break;
    }
    return temperature_c(freq_hz);
  }
};

}  // namespace resotherm::core
