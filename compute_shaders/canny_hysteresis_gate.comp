#version 460
// Writes the indirect dispatch sizes of hysteresis round `round_index`: the full
// sizes when the previous round changed the map, zero otherwise, so converged frames
// skip the remaining rounds without a readback.
layout(local_size_x = 1) in;

layout(std430, binding = 0) buffer State { uint state[]; };

layout(push_constant) uniform Params {
  int round_index;
  int rounds;
  uint column_groups;
  uint row_groups;
} pc;

void main() {
  bool go_on = state[pc.round_index - 1] != 0u;
  uint base = uint(pc.rounds + 6 * pc.round_index);
  state[base + 0u] = go_on ? pc.column_groups : 0u;
  state[base + 1u] = 1u;
  state[base + 2u] = 1u;
  state[base + 3u] = go_on ? pc.row_groups : 0u;
  state[base + 4u] = 1u;
  state[base + 5u] = 1u;
}
