/* A surface shader with a syntax error: the renderer reports it and uses the default surface. */
surface broken(float Kd = 1;) {
  Ci = Kd * ;
}
