/*
 * windowlight: light through a window with mullions (a slide projected from the light), falling
 * off with distance: the pane pattern is computed procedurally in the light's own space.
 * Exercises: illuminate with axis/angle, transform to "shader" space of Ps, pattern macros in a
 * light shader, user function defined before the shader.
 */
#include "patterns.h"

float panes(float x, y; uniform float nx, ny, frame)
{
    float px = repeat(x, nx);
    float py = repeat(y, ny);
    return pulse(frame, 1 - frame, 0.02, px) * pulse(frame, 1 - frame, 0.02, py);
}

light
windowlight(
    float intensity = 30;
    color lightcolor = color(1, 0.95, 0.85);
    point from = point "shader" (0, 0, 0);
    vector dir = vector "shader" (0, 0, 1);
    uniform float xpanes = 2, ypanes = 3, frame = 0.06;
    float width = 1, height = 1.5;)
{
    illuminate(from, dir, PI / 3) {
        point Pl = transform("shader", Ps);
        float x = xcomp(Pl) / zcomp(Pl);
        float y = ycomp(Pl) / zcomp(Pl);
        float inside = pulse(-width / 2, width / 2, 0.01, x) * pulse(-height / 2, height / 2, 0.01, y);
        float glass = panes(x / width + 0.5, y / height + 0.5, xpanes, ypanes, frame);
        Cl = intensity * lightcolor * inside * glass / (L . L);
    }
}
