#include "uavsim/render/raw_gl_loop.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "gl_program.h"
#include "osmesa_context.h"
#include "shaders.h"

namespace uavsim::render {

double RawOsMesaFps(long triangles, int width, int height, int frames) {
  const GlTurn turn;
  OsMesaContext context;
  double fps = 0.0;
  {
    Framebuffer framebuffer;
    framebuffer.Resize(width, height);
    GlProgram program(shaders::kTrivialVertex, shaders::kTrivialFragment);

    // A grid of cells over the whole screen, two triangles a cell, cut off at `triangles`.
    const long cells = std::max(1L, (triangles + 1) / 2);
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(cells))));
    std::vector<float> vertices;
    for (int y = 0; y <= side; ++y) {
      for (int x = 0; x <= side; ++x) {
        vertices.insert(vertices.end(), {-1.0f + 2.0f * x / side, -1.0f + 2.0f * y / side, 0.0f});
      }
    }
    std::vector<std::uint32_t> indices;
    for (long c = 0; c < cells && static_cast<long>(indices.size()) < 3 * triangles; ++c) {
      const auto x = static_cast<std::uint32_t>(c % side), y = static_cast<std::uint32_t>(c / side);
      const std::uint32_t a = y * (side + 1) + x, b = a + 1, d = a + side + 1, e = d + 1;
      indices.insert(indices.end(), {a, b, e});
      if (static_cast<long>(indices.size()) < 3 * triangles)
        indices.insert(indices.end(), {a, e, d});
    }
    GLuint vao = 0, buffers[2] = {0, 0};
    glGenVertexArrays(1, &vao);
    glGenBuffers(2, buffers);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                 vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glUseProgram(program.id());
    glEnable(GL_DEPTH_TEST);

    // What the renderer reads back for a frame with segmentation: RGB with the alpha channel
    // apart (its smoke coverage), then the class ids.
    RgbImage image;
    std::vector<std::uint8_t> alpha;
    SegmentationImage segmentation;
    const auto frame = [&] {
      framebuffer.Bind(true);
      framebuffer.Clear(framebuffer.whole(), {0.5f, 0.6f, 0.7f}, true);
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
      framebuffer.ReadColour(framebuffer.whole(), &image, &alpha);
      framebuffer.ReadSegmentation(framebuffer.whole(), &segmentation);
    };
    for (int i = 0; i < 20; ++i) frame();  // warm-up: shader variants are compiled on first use
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) frame();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fps = frames / wall_s;
    glDeleteBuffers(2, buffers);
    glDeleteVertexArrays(1, &vao);
  }
  return fps;
}

}  // namespace uavsim::render
