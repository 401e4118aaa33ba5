// An example host that writes an image file: the installed brick shader on a sphere, lit by a
// point light, through Mortar::mortar_image. Usage: render_file OUTPUT.png
#include <cstdio>
#include <string>

#include <mortar/image.h>
#include <mortar/mortar.h>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: render_file OUTPUT.png\n");
        return 2;
    }
    mortar::ShadingSystem sys;
    // From the installed sources; sys.compile_shipped("brick") would use the built-in copy.
    mortar::CompileResult brick = sys.compile_file(std::string(MORTAR_SHADER_DIR) + "/brick.sl");
    mortar::CompileResult light = sys.compile_shipped("pointlight");
    if (!brick.ok() || !light.ok()) {
        std::fputs((brick.text + light.text).c_str(), stderr);
        return 1;
    }
    std::string error;
    light.shader.set_param("from", {-2.0f, 2.0f, -3.0f});
    light.shader.set_param("intensity", 12.0f);
    mortar::RenderSettings settings;
    settings.width = settings.height = 64;
    settings.samples = 4;
    settings.lights = {light.shader};
    if (!mortar::render_to_file(sys, brick.shader, settings, argv[1], &error)) {
        std::fprintf(stderr, "render_file: %s\n", error.c_str());
        return 1;
    }
    std::printf("render_file: wrote %s\n", argv[1]);
    return 0;
}
