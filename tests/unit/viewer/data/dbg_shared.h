// Included by dbg_shared_surf.sl and dbg_shared_light.sl: a breakpoint's condition at a line of
// this function compiles against each shader that runs it (stage_session_test.cpp).
float dbg_fade(float d) {
  float f = 1 / (1 + d * d);
  return f;
}
