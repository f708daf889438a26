/* implicit_color: old shaders mixing point and color without casts (accepted with warnings). */
surface implicit_color(float scale = 1)
{
    point Pobj = transform("object", P);
    color c = Pobj * scale;
    point q = Cs;
    Ci = abs(c) + (q - point(0.5)) * 0;
    Oi = 1;
}
