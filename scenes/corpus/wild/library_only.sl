/* library_only: a file of functions only, compiled on its own to check it (no shader: giles
   writes nothing and says so in a note). */
float ramp(float x, lo, hi) { return clamp((x - lo) / (hi - lo), 0, 1); }
color tintby(color c; float amount) { return mix(c, color(1, 0.9, 0.7), ramp(amount, 0, 1)); }
