#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>
typedef void (*PFNCLAMP)(GLenum, GLenum);
int main(int argc,char**argv){
  int face = atoi(argv[1]); // 0 back, 1 front_and_back
  OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 16, 0, 0, NULL);
  static float buf[4*8*8];
  OSMesaMakeCurrent(c, buf, GL_FLOAT, 8, 8);
  printf("%s\n", glGetString(GL_RENDERER));
  glClearColor(0,0,0,0); glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_LIGHTING);
  float black[4]={0,0,0,1}, amb[4]={0.2f,0.2f,0.2f,1}, grey[4]={0.2f,0.2f,0.2f,1}, dif[4]={0.6f,0.5f,0.4f,1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, 1);
  glEnable(GL_LIGHT0); { float z[4]={0,0,0,1}, pos[4]={0,0,-1,0}; glLightfv(GL_LIGHT0,GL_AMBIENT,z); glLightfv(GL_LIGHT0,GL_DIFFUSE,z); glLightfv(GL_LIGHT0,GL_SPECULAR,z); glLightfv(GL_LIGHT0,GL_POSITION,pos);}
  int arrays = atoi(argv[2]);
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, grey);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, dif);
  glColorMaterial(face ? GL_FRONT_AND_BACK : GL_BACK, GL_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
  glShadeModel(GL_FLAT);
  if (!arrays) {
  glBegin(GL_TRIANGLES); // clockwise = back facing
  glColor3f(0,0,1); glNormal3f(0,0,1);
  glVertex2f(-1,-1); glVertex2f(-1,1); glVertex2f(1,-1);
  glEnd(); } else {
  static float v[9]={-1,-1,0, -1,1,0, 1,-1,0}, n[9]={0,0,1,0,0,1,0,0,1}, col[12]={0,0,1,1,0,0,1,1,0,0,1,1};
  glEnableClientState(GL_VERTEX_ARRAY); glEnableClientState(GL_NORMAL_ARRAY); glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3,GL_FLOAT,0,v); glNormalPointer(GL_FLOAT,0,n); glColorPointer(4,GL_FLOAT,0,col);
  glDrawArrays(GL_TRIANGLES,0,3); }
  glFinish();
  float* p = buf + 4*(2*8+2);
  printf("face=%s pixel %g %g %g %g (expect 0.04 0.04 0.04 1 from a_cm*a_cs, diffuse alpha 1)\n", face?"F&B":"BACK", p[0],p[1],p[2],p[3]);
  return 0;
}
