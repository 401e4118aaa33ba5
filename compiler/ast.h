// The abstract syntax tree the parser builds and the checker annotates.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "compiler/source.h"
#include "compiler/token.h"
#include "compiler/types.h"

namespace mortar {

struct Function;
struct BuiltinOverload;

enum class SymbolKind : unsigned char { Global, Param, Formal, Local };

/// A declared variable, as the checker resolved it.
struct Symbol {
    std::string name;
    SourceLoc loc;
    SymbolKind kind = SymbolKind::Local;
    Type type;
    bool varying = false;
    Detail detail = Detail::Default;  // as declared
    bool output = false;
    bool writable = true;
    char access = 'w';           // globals: as in runtime/globals.def ('r', 'w', 'i')
    Function* owner = nullptr;   // the function or shader that declared it (null: global)
    Symbol* outer = nullptr;     // an `extern` declaration: the variable it names
    bool assigned = false;
    bool warned_unassigned = false;
};

enum class ExprKind : unsigned char {
    Number,   // number
    String,   // str
    Ident,    // name
    Index,    // args[0] [ args[1] ]
    Call,     // name ( args )
    Cast,     // cast_type [space] args[0]: `color x`, `point "shader" (1,2,3)`
    Tuple,    // ( args ), three or sixteen elements
    Unary,    // op args[0]; op is MINUS, PLUS, NOT, INC, DEC (prefix)
    Postfix,  // args[0] op; op is INC or DEC
    Binary,   // args[0] op args[1]
    Assign,   // args[0] op args[1]; op is ASSIGN or a compound assignment
    Ternary,  // args[0] ? args[1] : args[2]
};

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;

struct Expr {
    ExprKind kind;
    SourceLoc loc;  // the operator, the name, or the first token
    int depth = 1;  // height of this subtree (the parser bounds it)
    TokKind op = TokKind::End;
    BaseType cast_type = BaseType::Error;
    double number = 0;
    std::string name;  // identifier, callee, or (decoded) string literal
    ExprPtr space;     // Cast: the space or color-space name, if given
    std::vector<ExprPtr> args;

    // Filled in by the checker.
    Type type;
    bool varying = false;
    Symbol* symbol = nullptr;                 // Ident
    const BuiltinOverload* builtin = nullptr;  // Call of a builtin
    Function* function = nullptr;             // Call of a user function
    BaseType binding = BaseType::Error;        // Call of a builtin: what its generic slots became
};

enum class StmtKind : unsigned char {
    Block,        // body
    Expr,         // expr
    Decl,         // decls
    Function,     // function (a nested function definition)
    If,           // cond, body[0], optional body[1]
    While,        // cond, body[0]
    For,          // init, cond, step (each optional), body[0]
    Break,        // level
    Continue,     // level
    Return,       // expr (optional)
    Illuminance,  // args, body[0]
    Illuminate,   // args, body[0]
    Solar,        // args, body[0]
    Empty,
};

/// One declared name: a shader parameter, a function formal or a local variable.
struct VarDecl {
    std::string name;
    SourceLoc loc;
    TypeSpec spec;
    int array_len = 0;  // 0: not an array; -1: `[]` (formals only); else the length
    ExprPtr array_len_expr;
    ExprPtr init;
    bool has_list_init = false;
    std::vector<ExprPtr> list_init;  // `= { a, b, c }`
    Symbol* symbol = nullptr;        // filled by the checker
};

struct Stmt;
using StmtPtr = std::unique_ptr<Stmt>;

struct Stmt {
    StmtKind kind;
    SourceLoc loc;
    int depth = 1;
    int level = 1;  // break N / continue N
    ExprPtr cond, init, step, expr;
    std::vector<ExprPtr> args;
    std::vector<StmtPtr> body;
    std::vector<VarDecl> decls;
    std::unique_ptr<Function> function;
};

enum class ShaderKind : unsigned char { None, Surface, Displacement, Light, Volume, Imager };

const char* shader_kind_name(ShaderKind k);

/// A user function or the shader itself (kind != None).
struct Function {
    ShaderKind kind = ShaderKind::None;
    TypeSpec ret;  // functions only
    std::string name;
    SourceLoc loc;
    std::vector<VarDecl> params;
    StmtPtr body;
    SourceLoc end_loc;  // the closing brace

    // Filled in by the checker.
    Function* enclosing = nullptr;
    bool reads_varying = false;  // touches varying state other than through its arguments
};

struct Program {
    std::vector<std::unique_ptr<Function>> functions;  // in source order, the shader among them
    Function* shader = nullptr;
    std::vector<std::unique_ptr<Symbol>> symbols;      // owned here; the tree points into it
};

}  // namespace mortar
