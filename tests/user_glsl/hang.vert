#version 120
// Never finishes (x grows to +inf, and inf == inf): glparity's tests use it to check
// that a hung evaluator is recorded as a timeout and the sweep goes on.
void main() {
  float x = gl_Vertex.x + 2.0;
  while (x == x) x = x * 2.0 + 1.0;
  gl_Position = ftransform();
  gl_FrontColor = vec4(x);
}
