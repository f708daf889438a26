/*
 * null: the standard null shader (RISpec 3.2.1 Appendix A.1), a placeholder that does nothing.
 * The spec has one null shader for every class; a .slc file carries one shader type, so this
 * file is the surface one (it leaves Ci and Oi at their defaults). The renderer treats the name
 * "null" in any shader request (Surface, Displacement, Atmosphere, Imager, LightSource...) as
 * "no shader of this class", which is the same thing for every class.
 */
surface
null()
{
}
