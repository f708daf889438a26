// Diffuse over an illuminance loop, with output varyings written as AOVs.
surface dbg_lit(float Kd = 0.8; output varying float lit = 0; output varying color diffcol = 0) {
  normal Nf = faceforward(normalize(N), I);
  color sum = 0;
  illuminance(P, Nf, PI / 2) {
    float k = normalize(L) . Nf;
    sum += Cl * k;
  }
  lit = comp(sum, 0);
  diffcol = Kd * sum;
  Ci = Cs * (ambient() + diffcol);
  Oi = Os;
}
