// The control-node edge search (thesis §6.4, Fig. 6.2), shared by edge_search.comp
// (hidden-line test on a depth render) and edge_search_raycast.comp (on the objects'
// triangles): from each node, walk along its edge normal in both directions, nearest
// first, up to the cutoff, and record the signed distances of the first K edge pixels
// of the Canny bit plane. Optionally an
// edge pixel only counts when its gradient lies within an angle of the normal.
// With SUBPIXEL each edge pixel is refined to the peak of a parabola through its
// gradient magnitude and its two non-maximum-suppression neighbours, and the distance
// is that peak's offset along the normal: whole-pixel residuals would dominate the
// pose jitter of a still camera.
layout(local_size_x = 64) in;

layout(constant_id = 0) const bool CHECK_DIRECTION = false;
layout(constant_id = 1) const bool SUBPIXEL = true;
// Each node first takes the hidden-line test (visible(), defined by the shader that
// includes this file, from a depth render or by casting rays at the objects'
// triangles): it is hidden, and searches nothing, when a surface is clearly nearer at
// its pixel and on both sides of it across the edge (the edge's own faces lie on one
// side or the other). Hidden nodes come back as -infinity.

layout(binding = 0) uniform utextureBuffer edges;     // R32: a bit per pixel, set on edges (the Canny bit plane)
layout(binding = 1) uniform utextureBuffer gradient;  // R32: int16 dx, dy per pixel (used when CHECK_DIRECTION)
layout(binding = 2) uniform textureBuffer nodes;      // R32G32B32A32_SFLOAT, two per node: x, y, normal x, normal y; camera z
layout(std430, binding = 3) writeonly buffer Hits { vec4 hits[]; };  // per node: K distances, NaN when unused
layout(binding = 4) uniform utextureBuffer magnitude;  // R16: L1 magnitude (bits 0-13) and NMS sector (14-15)

layout(push_constant) uniform Params {
  int width;
  int height;
  int stride;     // entries per row of the gradient and magnitude images
  int node_count;
  int cutoff;     // steps of one pixel along the normal, each way
  int k;          // hypotheses wanted, at most 4
  float min_cos;  // |cos| between gradient and normal an edge must reach (CHECK_DIRECTION)
  int edge_words; // words per row of the edge bits
  ivec4 roi;      // x0, y0, x1, y1: the front end's valid rectangle; no edges outside
  ivec4 window;   // where the depth render is defined; nothing is drawn outside it
  float near_plane, far_plane;  // of the depth render
  float tolerance;  // relative depth difference that hides a node
  int hidden_line;  // nonzero: the test is on; zero: every node is searched
  vec4 intrinsics;  // fx, fy, cx, cy of the node pixels (ray casting)
  int triangle_count;  // occluder triangles (ray casting)
} pc;

bool visible(vec2 p, vec2 n, float z);

bool edgeAt(ivec2 q, vec2 normal) {
  if (q.x < pc.roi.x || q.y < pc.roi.y || q.x >= pc.roi.z || q.y >= pc.roi.w) return false;
  if (((texelFetch(edges, q.y * pc.edge_words + (q.x >> 5)).x >> uint(q.x & 31)) & 1u) == 0u) return false;
  int offset = q.y * pc.stride + q.x;
  if (!CHECK_DIRECTION) return true;
  uint g = texelFetch(gradient, offset).x;
  vec2 grad = vec2(float(int(g << 16) >> 16), float(int(g) >> 16));
  float len = length(grad);
  return len > 0.0 && abs(dot(grad, normal)) >= pc.min_cos * len;
}

float magnitudeAt(ivec2 q) {
  if (q.x < 0 || q.y < 0 || q.x >= pc.width || q.y >= pc.height) return 0.0;
  return float(texelFetch(magnitude, q.y * pc.stride + q.x).x & 0x3FFFu);
}

// The signed distance from node p along n to the edge through pixel q.
float edgeDistance(ivec2 q, vec2 p, vec2 n) {
  vec2 e = vec2(q);
  if (SUBPIXEL) {
    uint sector = texelFetch(magnitude, q.y * pc.stride + q.x).x >> 14;
    ivec2 u = sector == 0u ? ivec2(1, 0) : (sector == 1u ? ivec2(0, 1) : (sector == 2u ? ivec2(1, 1) : ivec2(1, -1)));
    float before = magnitudeAt(q - u), at = magnitudeAt(q), after = magnitudeAt(q + u);
    float curvature = before - 2.0 * at + after;
    if (curvature < 0.0) e += clamp(0.5 * (before - after) / curvature, -0.5, 0.5) * vec2(u);
  }
  return dot(e - p, n);
}

// A walk through every pixel the ray from p along dir enters, in order (a 4-connected
// path, so it cannot slip between the pixels of an 8-connected Canny edge the way
// fixed steps along a slanted normal do).
struct Walk {
  ivec2 q, step;
  vec2 t_next, t_delta;  // ray distance to the next x and y pixel boundary; between boundaries
};

Walk startWalk(vec2 p, vec2 dir, ivec2 q0) {
  const float never = 1e30;
  Walk w;
  w.q = q0;
  w.step = ivec2(dir.x > 0.0 ? 1 : -1, dir.y > 0.0 ? 1 : -1);
  w.t_delta = vec2(dir.x != 0.0 ? 1.0 / abs(dir.x) : never, dir.y != 0.0 ? 1.0 / abs(dir.y) : never);
  w.t_next = vec2(dir.x != 0.0 ? (float(q0.x) + 0.5 * float(w.step.x) - p.x) / dir.x : never,
                  dir.y != 0.0 ? (float(q0.y) + 0.5 * float(w.step.y) - p.y) / dir.y : never);
  return w;
}

// Moves into the next pixel and returns the ray distance at which it is entered.
float advance(inout Walk w) {
  float t;
  if (w.t_next.x <= w.t_next.y) {
    t = w.t_next.x;
    w.q.x += w.step.x;
    w.t_next.x += w.t_delta.x;
  } else {
    t = w.t_next.y;
    w.q.y += w.step.y;
    w.t_next.y += w.t_delta.y;
  }
  return t;
}

void main() {
  int i = int(gl_GlobalInvocationID.x);
  if (i >= pc.node_count) return;
  vec4 node = texelFetch(nodes, 2 * i);
  vec2 p = node.xy, n = node.zw;
  if (!visible(p, n, texelFetch(nodes, 2 * i + 1).x)) {
    hits[i] = vec4(uintBitsToFloat(0xFF800000u));  // -infinity: hidden
    return;
  }
  vec4 found = vec4(uintBitsToFloat(0x7FC00000u));  // quiet NaN: no hypothesis
  int count = 0;
  ivec2 q0 = ivec2(floor(p + 0.5));
  if (edgeAt(q0, n)) found[count++] = edgeDistance(q0, p, n);
  // Both walks advance in turn by distance, so hypotheses come nearest first.
  Walk ahead = startWalk(p, n, q0), behind = startWalk(p, -n, q0);
  float t_ahead = advance(ahead), t_behind = advance(behind);
  while (count < pc.k) {
    bool forward = t_ahead <= t_behind;
    if ((forward ? t_ahead : t_behind) > float(pc.cutoff)) break;
    ivec2 q = forward ? ahead.q : behind.q;
    if (edgeAt(q, n)) found[count++] = edgeDistance(q, p, n);
    if (forward) t_ahead = advance(ahead);
    else t_behind = advance(behind);
  }
  hits[i] = found;
}
