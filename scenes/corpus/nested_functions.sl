/*
 * nested_functions: functions defined inside the shader body and inside another function,
 * reaching the enclosing scope's variables with `extern`.
 * Exercises: nested function definitions, extern declarations of locals and of shader
 * parameters, functions returning colours, void functions with output parameters, overloading a
 * user function by argument type.
 */
surface
nested_functions(
    float Ka = 1, Kd = .7, Ks = .4, roughness = .15;
    float bands = 5;
    color warm = color(.9, .5, .2), cool = color(.2, .4, .9);)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    float shade_count = 0;

    /* reads the shader parameters through extern */
    color ramp(float x)
    {
        extern color warm, cool;
        extern float bands;
        float q = floor(x * bands) / max(bands - 1, 1);
        return mix(cool, warm, clamp(q, 0, 1));
    }

    /* overloaded on its argument type */
    color ramp(point p)
    {
        return ramp(float noise(p * 3));
    }

    /* a function inside a function; both update an enclosing local */
    void lit(color base; output color result)
    {
        extern normal Nf;
        extern vector V;
        extern float shade_count;
        extern float Ka, Kd;

        color highlight()
        {
            extern normal Nf;
            extern vector V;
            extern float shade_count;
            extern float Ks, roughness;
            shade_count += 1;
            return Ks * specular(Nf, V, roughness);
        }

        shade_count += 1;
        result = base * (Ka * ambient() + Kd * diffuse(Nf)) + highlight();
    }

    color Ct = (u < 0.5) ? ramp(v) : ramp(transform("shader", P));
    color Cout;
    lit(Ct, Cout);
    Oi = Os;
    Ci = Os * Cout * (shade_count == 2 ? 1 : 0.5);
}
