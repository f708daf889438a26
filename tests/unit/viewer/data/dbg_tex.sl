surface dbg_tex(string map = "dbg_checker.tx"; float rep = 4;) {
  color c = texture(map, s * rep, t * 2, "width", 1);
  color d = texture(map);
  Ci = c * d;
  Oi = 1;
}
