// Shared by the SIFT passes: the keypoint records they exchange, per-octave geometry,
// OpenCV's border rule and its fast arctangent (so orientation bins fall where
// cv::SIFT puts them).

// A refined scale-space extremum, in its octave's pixels.
struct SiftCandidate {
  vec4 where;  // x, y (sub-pixel), sigma in octave pixels, |contrast|
  ivec4 cell;  // octave, layer, integer column and row after refinement
};

// A keypoint with one dominant orientation.
struct SiftOriented {
  vec4 where;   // as SiftCandidate
  vec4 extra;   // orientation in degrees [0, 360) (counter-clockwise in image axes, y down), octave, layer, 0
};

struct SiftOctave {
  int offset;  // first float of layer 0 in the pyramid buffer
  int width;
  int height;
  int stride;  // floats per row: the width padded to a multiple of 8
  int dog_offset;  // first float of DoG layer 0 in the DoG buffer
  int pad0, pad1, pad2;
};

// cv::borderInterpolate(BORDER_REFLECT_101), reflecting as often as a kernel wider
// than the image needs.
int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

// cv::fastAtan2: degrees in [0, 360), polynomial accurate to about 0.01 degrees.
float fastAtan2Deg(float y, float x) {
  const float p1 = 0.9997878412794807 * 57.29577951308232;
  const float p3 = -0.3258083974640975 * 57.29577951308232;
  const float p5 = 0.1555786518463281 * 57.29577951308232;
  const float p7 = -0.04432655554792128 * 57.29577951308232;
  float ax = abs(x), ay = abs(y), a;
  if (ax >= ay) {
    float c = ay / (ax + 1e-30), c2 = c * c;
    a = (((p7 * c2 + p5) * c2 + p3) * c2 + p1) * c;
  } else {
    float c = ax / (ay + 1e-30), c2 = c * c;
    a = 90.0 - (((p7 * c2 + p5) * c2 + p3) * c2 + p1) * c;
  }
  if (x < 0) a = 180.0 - a;
  if (y < 0) a = 360.0 - a;
  return a;
}
