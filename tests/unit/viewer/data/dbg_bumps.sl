// Ripples along s (tests/unit/viewer/stage_session_test.cpp).
displacement dbg_bumps(float Km = 0.04; float freq = 5) {
  float h = Km * sin(s * freq * 2 * PI);
  P += h * normalize(N);
  N = calculatenormal(P);
}
