#version 120
// Runs for hours: llvmpipe caps every loop at 65535 iterations, so the loop body is a
// thousand dependent operations (about 6.5e7 per vertex). glparity's tests use it to
// check that a hung evaluator is recorded as a timeout and the sweep goes on.
#define STEP x = fract(x * 1.618034 + 0.1);
#define STEP10 STEP STEP STEP STEP STEP STEP STEP STEP STEP STEP
#define STEP100 STEP10 STEP10 STEP10 STEP10 STEP10 STEP10 STEP10 STEP10 STEP10 STEP10
#define STEP1000 STEP100 STEP100 STEP100 STEP100 STEP100 STEP100 STEP100 STEP100 STEP100 STEP100
void main() {
  float x = gl_Vertex.x;
  for (int i = 0; i < 65535; ++i) { STEP1000 }
  gl_Position = ftransform();
  gl_FrontColor = vec4(x);
}
