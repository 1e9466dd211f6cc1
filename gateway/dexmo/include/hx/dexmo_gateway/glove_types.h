// Glove state and command as the gateway library sees them (the node converts
// them to/from hx/glove/{glove}/state and hx/glove/{glove}/command).
#pragma once

#include <array>
#include <cstdint>

namespace hx::dexmo_gateway {

constexpr int kFingerCount = 5;  ///< thumb, index, middle, ring, little

/// Palmar: the driver resists flexion past γ (β > γ); dorsal: resists extension (β < γ).
/// The values are the wire's (FEEDBACK_PALMAR, FEEDBACK_DORSAL in idl/hx/glove.idl).
enum class ConstraintDirection : std::uint8_t { palmar = 0, dorsal = 1 };

struct FingerCommand {
  double target_bend = 0.0;  ///< γ, normalised 0..1 like the sensor
  double stiffness = 0.0;    ///< a, 0..1.5
  ConstraintDirection direction = ConstraintDirection::palmar;
  bool enabled = true;
};

struct GloveCommand {
  std::array<FingerCommand, kFingerCount> fingers{};
};

struct GloveReading {
  std::int64_t stamp_ns = 0;
  std::array<double, kFingerCount> bend{};       ///< β, 0..1 (quantized)
  std::array<double, kFingerCount> abduction{};  ///< 0..1 (thumb: CMC abduction)
  double thumb_cmc_flex = 0.0;                   ///< 0..1
  /// The command the device applies now (after its own latch), as it reports it.
  std::array<double, kFingerCount> applied_target{};     ///< γ
  std::array<double, kFingerCount> applied_stiffness{};  ///< a
};

}  // namespace hx::dexmo_gateway
