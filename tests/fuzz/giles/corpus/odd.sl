surface s() { float a[3]; a[5] = 1; Ci = a[-1] + texture("x"[9]); gather("", P, I, 1, 4, "surface:Ci", Ci) {} }
