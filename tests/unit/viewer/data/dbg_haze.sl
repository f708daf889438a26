// Exponential haze by distance from the eye.
volume dbg_haze(float density = 0.05; color haze = color(0.5, 0.6, 0.7)) {
  float d = length(I);
  float k = 1 - exp(-density * d);
  Ci = mix(Ci, haze * Oi, k);
}
