#pragma once
// Every price a robot pays, in one struct. Defaults are those of shared/specs/energy.md; the
// source of each is in docs/ENERGY.md. Field names are the scenario keys.
#include "sim/op_counts.hpp"
#include "sim/problems.hpp"

namespace mite::energy {

// MAC precisions are the kernel's (sim/op_counts.hpp): what an algorithm counts is what is priced.
using sim::Precision;

struct CostModel {
  // pJ per multiply-accumulate at fp32. The paper's target ("shrinking process nodes and
  // decreased bit precision enable a MAC cost approaching 1 pJ"); Horowitz's 45 nm fp32
  // mult + add would be 3.7 + 0.9 = 4.6 pJ.
  double mac_fp32_pj = 1.0;
  // pJ per int8 MAC: Horowitz 45 nm, 8-bit mult 0.2 pJ + 8-bit add 0.03 pJ.
  double mac_int8_pj = 0.2 + 0.03;
  // pJ per ternary-weight MAC. Assumption: with weights in {-1, 0, +1} the multiply becomes a
  // sign select, leaving one 8-bit add (Horowitz 0.03 pJ).
  double mac_ternary_pj = 0.03;
  // pJ per element-wise op (activation, batch norm, residual add). Assumption of the spec.
  double elementwise_op_pj = 1.0;
  // pJ per comparison (threshold tests, argmin steps, max-pool compares). Assumption: priced
  // like an element-wise op; Horowitz puts the subtraction behind it at 0.03 pJ (8-bit int)
  // to 0.9 pJ (fp32 add).
  double comparison_pj = 1.0;
  // nJ per pixel read: 10 uJ per 128x128 frame (Choy 2003) = 10'000 nJ / 16'384 pixels.
  double pixel_read_nj = 10'000.0 / (128.0 * 128.0);
  // nJ per reading of a downward range sensor (robots/altimeter.hpp). ST VL53L1X datasheet:
  // 16 mA average while ranging at 2.8 V over the shortest timing budget, 20 ms: 0.896 mJ.
  double range_reading_nj = 16e-3 * 2.8 * 20e-3 * 1e9;
  // nJ per bit the radio sends (paper: 1 nJ/bit at 1 Mbit/s).
  double radio_tx_nj_per_bit = 1.0;
  // nJ per bit the radio receives. Assumption: the same as sending.
  double radio_rx_nj_per_bit = 1.0;
  // End-to-end networking overhead: every bit sent costs this many bits on the air (paper: x10).
  double networking_overhead = 10.0;
  // Electrical power = mechanical power / actuator_efficiency + actuator_static_power_w.
  // Neutral defaults (lossless, no static draw): robots/ sets per-kind values with sources.
  double actuator_efficiency = 1.0;
  // W drawn by each powered actuator whatever it does (drivers, bias). Neutral default 0.
  double actuator_static_power_w = 0.0;
  // W the robot draws whenever it is alive (clocks, always-on logic). Neutral default 0.
  double idle_power_w = 0.0;
};

// pJ per MAC at `precision`.
double mac_price_pj(const CostModel& model, Precision precision);

// Every problem with `model`, each starting with the field name ("mac_int8_pj: ..."); empty if
// the model is usable. Prices and powers must be finite and >= 0, the overhead finite and >= 1,
// the efficiency in (0, 1].
sim::Problems validate(const CostModel& model);

// Electrical watts an actuator draws while delivering `mechanical_power_w` (>= 0) of
// mechanical power: mechanical / efficiency + static draw.
double actuator_electrical_power_w(const CostModel& model, double mechanical_power_w);

}  // namespace mite::energy
