// Helpers shared by the renderer's tests: a shader instance compiled from text or a file (a
// failed compile fails the test with the diagnostics).
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "compiler/frontend.h"
#include "runtime/render/render.h"

namespace mortar::test {

inline render::ShaderInstance compile_text(const std::string& name, const std::string& text) {
    FrontEnd fe;
    render::ShaderInstance s;
    EXPECT_TRUE(fe.run_text(name, text, {}) && fe.generate(s.program)) << fe.report();
    return s;
}

inline render::ShaderInstance compile_file(const std::string& path) {
    FrontEnd fe;
    render::ShaderInstance s;
    EXPECT_TRUE(fe.run_file(path, {}) && fe.generate(s.program)) << fe.report();
    return s;
}

}  // namespace mortar::test
