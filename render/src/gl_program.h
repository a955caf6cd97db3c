// A linked GLSL program; compile and link errors throw with the driver's log.
#pragma once

#include <string>

#include "gl.h"

namespace uavsim::render {

class GlProgram {
 public:
  /// Compiles both stages as `#version 330 core`, with `defines` (whole lines) before each source.
  GlProgram(const char* vertex_source, const char* fragment_source,
            const std::string& defines = "");
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  GLuint id() const { return id_; }
  /// The uniform's location, -1 if the program does not use it (GL then ignores the setter).
  GLint Uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

}  // namespace uavsim::render
