// Code generation: the checked tree to bytecode, with uniform/varying inference, constant folding,
// inlined user functions, register reuse and dead-code removal.
#pragma once

#include <string>
#include <vector>

#include "compiler/ast.h"
#include "compiler/diagnostics.h"
#include "runtime/bytecode.h"

namespace mortar {

struct CodegenOptions {
    bool optimize = true;  // constant folding and dead-code removal
    /// --bandlimit: each nonlinear operation on a varying float becomes its mean under the
    /// footprint's gaussian (docs/architecture.md, "Bandlimiting"); varying conditionals blend.
    bool bandlimit = false;
    /// Where the pass says what it did at each place ("file:line: what"), if not null.
    std::vector<std::string>* bandlimit_notes = nullptr;
};

/// Generates `out` from a program that passed the checker. Reports what it cannot generate (a
/// construct this version does not support yet) as errors; returns false then.
bool generate_code(const Program& program, const SourceManager& sm, Diagnostics& diags,
                   const CodegenOptions& options, bc::Program& out);

}  // namespace mortar
