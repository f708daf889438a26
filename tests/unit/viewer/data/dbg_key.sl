// A point light with inverse-square falloff.
light dbg_key(float intensity = 4; color lightcolor = 1; point from = point "shader" (0, 0, 0)) {
  illuminate(from) {
    float d2 = L . L;
    Cl = intensity * lightcolor / d2;
  }
}
