// The OpenGL API as libOSMesa exports it: prototypes straight from the headers, no loader. Only
// render/src includes this; nothing of GL leaves the module.
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
