#pragma once
/// Core-profile OpenGL declarations for the drawing code (internal). The functions are
/// exported by libOSMesa itself; do not link libGL as well (STACK.md).

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
