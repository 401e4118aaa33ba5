// The RSL grammar. Actions only build nodes; scopes, types and symbols belong to the checker.
%require "3.8"
%language "c++"
%skeleton "lalr1.cc"
%define api.namespace {mortar::yy}
%define api.parser.class {Parser}
%define api.value.type variant
%define api.token.constructor
%define api.token.prefix {TOK_}
%define api.location.type {mortar::SourceRange}
%define parse.error custom
%locations
%expect 0
%param {mortar::ParseContext& ctx}

%code requires {
#include "compiler/parse.h"
}

%code {
#include <algorithm>

#include <fmt/format.h>

namespace mortar::yy {
Parser::symbol_type yylex(mortar::ParseContext& ctx);
}
#define YYLLOC_DEFAULT(Cur, Rhs, N)                                  \
    do {                                                             \
        if (N) {                                                     \
            (Cur).begin = YYRHSLOC(Rhs, 1).begin;                    \
            (Cur).end = YYRHSLOC(Rhs, N).end;                        \
        } else {                                                     \
            (Cur).begin = (Cur).end = YYRHSLOC(Rhs, 0).end;          \
        }                                                            \
    } while (0)
// Stops the parse when a node grows past the depth limit.
#define MORTAR_DEPTH(node) do { if (!ctx.check_depth((node)->depth, (node)->loc)) YYABORT; } while (0)
using namespace mortar;
}

%token END 0 "end of file"
%token <std::string> IDENT "identifier"
%token <double> NUMBER "number"
%token <std::string> STRING_LIT "string literal"
%token LPAREN "(" RPAREN ")" LBRACE "{" RBRACE "}" LBRACKET "[" RBRACKET "]" SEMI ";"
       COMMA "," DOT "." CARET "^" PLUS "+" MINUS "-" STAR "*" SLASH "/" ASSIGN "="
       PLUS_ASSIGN "+=" MINUS_ASSIGN "-=" STAR_ASSIGN "*=" SLASH_ASSIGN "/=" EQ "==" NE "!="
       LT "<" GT ">" LE "<=" GE ">=" AND "&&" OR "||" NOT "!" QUESTION "?" COLON ":"
       INC "++" DEC "--" HASH "#" HASHHASH "##"
%token FLOAT "float" COLOR "color" POINT "point" VECTOR "vector" NORMAL "normal"
       MATRIX "matrix" STRING "string" VOID "void" UNIFORM "uniform" VARYING "varying"
       OUTPUT "output" EXTERN "extern" SURFACE "surface" DISPLACEMENT "displacement"
       LIGHT "light" VOLUME "volume" IMAGER "imager" IF "if" ELSE "else" WHILE "while"
       FOR "for" BREAK "break" CONTINUE "continue" RETURN "return"
       ILLUMINANCE "illuminance" ILLUMINATE "illuminate" SOLAR "solar"

%type <ExprPtr> expr opt_expr
%type <std::vector<ExprPtr>> args opt_args
%type <StmtPtr> stmt block
%type <std::vector<StmtPtr>> stmts
%type <BaseType> type
%type <Detail> detail
%type <TypeSpec> decl_type
%type <VarDecl> declarator
%type <std::vector<VarDecl>> declarators
%type <FormalItem> formal
%type <std::vector<FormalItem>> formal_list
%type <std::vector<VarDecl>> formals
%type <std::unique_ptr<Function>> function shader
%type <ShaderKind> shader_kind

// Lowest to highest. DECL makes `float x` at the start of a statement a declaration, not a cast;
// STRING_LIT's low rank makes `point "shader" -x` a space-qualified cast of `-x`.
%precedence STRING_LIT
%precedence THEN
%precedence ELSE
%right "=" "+=" "-=" "*=" "/="
%right "?" ":"
%left "||"
%left "&&"
%left "==" "!="
%left "<" ">" "<=" ">="
%left "+" "-"
%left "^"
%left "*" "/"
%left "."
%precedence UNARY
%precedence "++" "--" "["
%precedence IDENT
%precedence DECL

%%

program
  : %empty
  | program function  { ctx.program.functions.push_back(std::move($2)); }
  | program shader    {
        if (ctx.program.shader) {
            ctx.diags.error($2->loc, "only one shader may be defined in a file")
                .notes.push_back({ctx.program.shader->loc, "previous shader is here"});
        } else {
            ctx.program.shader = $2.get();
        }
        ctx.program.functions.push_back(std::move($2));
    }
  | program error "}"      { yyerrok; }
  | program error ";"      { yyerrok; }
  ;

shader_kind
  : "surface"       { $$ = ShaderKind::Surface; }
  | "displacement"  { $$ = ShaderKind::Displacement; }
  | "light"         { $$ = ShaderKind::Light; }
  | "volume"        { $$ = ShaderKind::Volume; }
  | "imager"        { $$ = ShaderKind::Imager; }
  ;

shader
  : shader_kind IDENT "(" formals ")" block {
        $$ = std::make_unique<Function>();
        $$->kind = $1;
        $$->name = std::move($2);
        $$->loc = @2.begin;
        $$->params = std::move($4);
        $$->end_loc = @6.end;
        --$$->end_loc.column;  // the '}' itself: a range ends one column past it
        $$->body = std::move($6);
    }
  ;

function
  : decl_type IDENT "(" formals ")" block {
        $$ = std::make_unique<Function>();
        $$->ret = $1;
        $$->name = std::move($2);
        $$->loc = @2.begin;
        $$->params = std::move($4);
        $$->end_loc = @6.end;
        --$$->end_loc.column;  // the '}' itself: a range ends one column past it
        $$->body = std::move($6);
    }
  ;

formals
  : %empty                { }
  | formal_list           { $$ = resolve_formals(std::move($1), ctx.diags); }
  | formal_list ";"       { $$ = resolve_formals(std::move($1), ctx.diags); }
  ;

formal_list
  : formal                      { $$.push_back(std::move($1)); }
  | formal_list ";" formal      { $3.after_semicolon = true; $1.push_back(std::move($3)); $$ = std::move($1); }
  | formal_list "," formal      { $1.push_back(std::move($3)); $$ = std::move($1); }
  ;

formal
  : decl_type declarator  { $$.has_type = true; $$.spec = $1; $$.decl = std::move($2); }
  | declarator            { $$.decl = std::move($1); }
  ;

type
  : "float"   { $$ = BaseType::Float; }
  | "color"   { $$ = BaseType::Color; }
  | "point"   { $$ = BaseType::Point; }
  | "vector"  { $$ = BaseType::Vector; }
  | "normal"  { $$ = BaseType::Normal; }
  | "matrix"  { $$ = BaseType::Matrix; }
  | "string"  { $$ = BaseType::String; }
  | "void"    { $$ = BaseType::Void; }
  ;

detail
  : "uniform"  { $$ = Detail::Uniform; }
  | "varying"  { $$ = Detail::Varying; }
  ;

decl_type
  : type %prec DECL                  { $$.base = $1; }
  | detail type                      { $$.detail = $1; $$.base = $2; }
  | "output" type                    { $$.output = true; $$.base = $2; }
  | "output" detail type             { $$.output = true; $$.detail = $2; $$.base = $3; }
  | "extern" type                    { $$.is_extern = true; $$.base = $2; }
  | "extern" detail type             { $$.is_extern = true; $$.detail = $2; $$.base = $3; }
  | "extern" "output" type           { $$.is_extern = true; $$.output = true; $$.base = $3; }
  | "extern" "output" detail type    { $$.is_extern = true; $$.output = true; $$.detail = $3; $$.base = $4; }
  ;

declarator
  : IDENT                            { $$.name = std::move($1); $$.loc = @1.begin; }
  | IDENT "=" expr                   { $$.name = std::move($1); $$.loc = @1.begin; $$.init = std::move($3); }
  | IDENT "[" expr "]"               { $$.name = std::move($1); $$.loc = @1.begin; $$.array_len_expr = std::move($3); }
  | IDENT "[" "]"                    { $$.name = std::move($1); $$.loc = @1.begin; $$.array_len = -1; }
  | IDENT "[" expr "]" "=" "{" args "}" {
        $$.name = std::move($1); $$.loc = @1.begin; $$.array_len_expr = std::move($3);
        $$.has_list_init = true; $$.list_init = std::move($7);
    }
  | IDENT "[" "]" "=" "{" args "}" {
        $$.name = std::move($1); $$.loc = @1.begin; $$.array_len = -1;
        $$.has_list_init = true; $$.list_init = std::move($6);
    }
  ;

declarators
  : declarator                  { $$.push_back(std::move($1)); }
  | declarators "," declarator  { $1.push_back(std::move($3)); $$ = std::move($1); }
  ;

block
  : "{" stmts "}"  { $$ = make_stmt(StmtKind::Block, @1.begin); $$->depth = depth_over($2) + 1;
                     $$->body = std::move($2); MORTAR_DEPTH($$); }
  ;

stmts
  : %empty       { }
  | stmts stmt   { $1.push_back(std::move($2)); $$ = std::move($1); }
  ;

stmt
  : block                  { $$ = std::move($1); }
  | expr ";"               { $$ = make_stmt(StmtKind::Expr, $1->loc); $$->depth = $1->depth + 1; $$->expr = std::move($1); }
  | ";"                    { $$ = make_stmt(StmtKind::Empty, @1.begin); }
  | decl_type declarators ";" {
        $$ = make_stmt(StmtKind::Decl, @1.begin);
        for (auto& d : $2) { d.spec = $1; if (d.init) $$->depth = std::max($$->depth, d.init->depth + 1); }
        $$->decls = std::move($2);
    }
  | function               { $$ = make_stmt(StmtKind::Function, $1->loc); $$->depth = $1->body->depth + 1;
                             $$->function = std::move($1); MORTAR_DEPTH($$); }
  | "if" "(" expr ")" stmt %prec THEN {
        $$ = make_stmt(StmtKind::If, @1.begin); $$->depth = std::max($3->depth, $5->depth) + 1;
        $$->cond = std::move($3); $$->body.push_back(std::move($5)); MORTAR_DEPTH($$);
    }
  | "if" "(" expr ")" stmt "else" stmt {
        $$ = make_stmt(StmtKind::If, @1.begin);
        $$->depth = std::max({$3->depth, $5->depth, $7->depth}) + 1;
        $$->cond = std::move($3); $$->body.push_back(std::move($5)); $$->body.push_back(std::move($7));
        MORTAR_DEPTH($$);
    }
  | "while" "(" expr ")" stmt {
        $$ = make_stmt(StmtKind::While, @1.begin); $$->depth = std::max($3->depth, $5->depth) + 1;
        $$->cond = std::move($3); $$->body.push_back(std::move($5)); MORTAR_DEPTH($$);
    }
  | "for" "(" opt_expr ";" opt_expr ";" opt_expr ")" stmt {
        $$ = make_stmt(StmtKind::For, @1.begin); $$->depth = $9->depth + 1;
        $$->init = std::move($3); $$->cond = std::move($5); $$->step = std::move($7);
        $$->body.push_back(std::move($9)); MORTAR_DEPTH($$);
    }
  | "break" ";"            { $$ = make_stmt(StmtKind::Break, @1.begin); }
  | "break" NUMBER ";"     { $$ = make_stmt(StmtKind::Break, @1.begin); $$->level = static_cast<int>(std::min($2, 1e6)); if ($2 != $$->level || $2 < 1) $$->level = 0; }
  | "continue" ";"         { $$ = make_stmt(StmtKind::Continue, @1.begin); }
  | "continue" NUMBER ";"  { $$ = make_stmt(StmtKind::Continue, @1.begin); $$->level = static_cast<int>(std::min($2, 1e6)); if ($2 != $$->level || $2 < 1) $$->level = 0; }
  | "return" opt_expr ";"  { $$ = make_stmt(StmtKind::Return, @1.begin); $$->expr = std::move($2); }
  | "illuminance" "(" args ")" stmt {
        $$ = make_stmt(StmtKind::Illuminance, @1.begin); $$->depth = $5->depth + 1;
        $$->args = std::move($3); $$->body.push_back(std::move($5)); MORTAR_DEPTH($$);
    }
  | "illuminate" "(" args ")" stmt {
        $$ = make_stmt(StmtKind::Illuminate, @1.begin); $$->depth = $5->depth + 1;
        $$->args = std::move($3); $$->body.push_back(std::move($5)); MORTAR_DEPTH($$);
    }
  | "solar" "(" opt_args ")" stmt {
        $$ = make_stmt(StmtKind::Solar, @1.begin); $$->depth = $5->depth + 1;
        $$->args = std::move($3); $$->body.push_back(std::move($5)); MORTAR_DEPTH($$);
    }
  | error ";"              { $$ = make_stmt(StmtKind::Empty, @2.begin); yyerrok; }
  ;

opt_expr
  : %empty  { }
  | expr    { $$ = std::move($1); }
  ;

opt_args
  : %empty  { }
  | args    { $$ = std::move($1); }
  ;

args
  : expr           { $$.push_back(std::move($1)); }
  | args "," expr  { $1.push_back(std::move($3)); $$ = std::move($1); }
  ;

expr
  : NUMBER     { $$ = make_expr(ExprKind::Number, @1.begin); $$->number = $1; }
  | STRING_LIT { $$ = make_expr(ExprKind::String, @1.begin); $$->name = std::move($1); }
  | IDENT      { $$ = make_expr(ExprKind::Ident, @1.begin); $$->name = std::move($1); }
  | IDENT "(" opt_args ")" {
        $$ = make_expr(ExprKind::Call, @1.begin); $$->name = std::move($1);
        $$->depth = depth_over($3) + 1; $$->args = std::move($3); MORTAR_DEPTH($$);
    }
  | "(" expr ")"                { $$ = std::move($2); }
  | "(" expr "," args ")" {
        $$ = make_expr(ExprKind::Tuple, @1.begin);
        $4.insert($4.begin(), std::move($2));
        $$->depth = depth_over($4) + 1; $$->args = std::move($4); MORTAR_DEPTH($$);
    }
  | expr "[" expr "]"  { $$ = make_binary(ExprKind::Index, TokKind::LBRACKET, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | type expr %prec UNARY {
        $$ = make_unary(ExprKind::Cast, TokKind::End, @1.begin, std::move($2));
        $$->cast_type = $1; MORTAR_DEPTH($$);
    }
  | type STRING_LIT expr %prec UNARY {
        $$ = make_unary(ExprKind::Cast, TokKind::End, @1.begin, std::move($3));
        $$->cast_type = $1;
        $$->space = make_expr(ExprKind::String, @2.begin); $$->space->name = std::move($2);
        MORTAR_DEPTH($$);
    }
  | "-" expr %prec UNARY   { $$ = make_unary(ExprKind::Unary, TokKind::MINUS, @1.begin, std::move($2)); MORTAR_DEPTH($$); }
  | "+" expr %prec UNARY   { $$ = make_unary(ExprKind::Unary, TokKind::PLUS, @1.begin, std::move($2)); MORTAR_DEPTH($$); }
  | "!" expr %prec UNARY   { $$ = make_unary(ExprKind::Unary, TokKind::NOT, @1.begin, std::move($2)); MORTAR_DEPTH($$); }
  | "++" expr %prec UNARY  { $$ = make_unary(ExprKind::Unary, TokKind::INC, @1.begin, std::move($2)); MORTAR_DEPTH($$); }
  | "--" expr %prec UNARY  { $$ = make_unary(ExprKind::Unary, TokKind::DEC, @1.begin, std::move($2)); MORTAR_DEPTH($$); }
  | expr "++"              { $$ = make_unary(ExprKind::Postfix, TokKind::INC, @2.begin, std::move($1)); MORTAR_DEPTH($$); }
  | expr "--"              { $$ = make_unary(ExprKind::Postfix, TokKind::DEC, @2.begin, std::move($1)); MORTAR_DEPTH($$); }
  | expr "." expr   { $$ = make_binary(ExprKind::Binary, TokKind::DOT, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "^" expr   { $$ = make_binary(ExprKind::Binary, TokKind::CARET, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "*" expr   { $$ = make_binary(ExprKind::Binary, TokKind::STAR, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "/" expr   { $$ = make_binary(ExprKind::Binary, TokKind::SLASH, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "+" expr   { $$ = make_binary(ExprKind::Binary, TokKind::PLUS, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "-" expr   { $$ = make_binary(ExprKind::Binary, TokKind::MINUS, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "<" expr   { $$ = make_binary(ExprKind::Binary, TokKind::LT, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr ">" expr   { $$ = make_binary(ExprKind::Binary, TokKind::GT, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "<=" expr  { $$ = make_binary(ExprKind::Binary, TokKind::LE, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr ">=" expr  { $$ = make_binary(ExprKind::Binary, TokKind::GE, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "==" expr  { $$ = make_binary(ExprKind::Binary, TokKind::EQ, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "!=" expr  { $$ = make_binary(ExprKind::Binary, TokKind::NE, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "&&" expr  { $$ = make_binary(ExprKind::Binary, TokKind::AND, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "||" expr  { $$ = make_binary(ExprKind::Binary, TokKind::OR, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "?" expr ":" expr {
        $$ = make_binary(ExprKind::Ternary, TokKind::QUESTION, @2.begin, std::move($1), std::move($3));
        $$->depth = std::max($$->depth, $5->depth + 1); $$->args.push_back(std::move($5)); MORTAR_DEPTH($$);
    }
  | expr "=" expr   { $$ = make_binary(ExprKind::Assign, TokKind::ASSIGN, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "+=" expr  { $$ = make_binary(ExprKind::Assign, TokKind::PLUS_ASSIGN, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "-=" expr  { $$ = make_binary(ExprKind::Assign, TokKind::MINUS_ASSIGN, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "*=" expr  { $$ = make_binary(ExprKind::Assign, TokKind::STAR_ASSIGN, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  | expr "/=" expr  { $$ = make_binary(ExprKind::Assign, TokKind::SLASH_ASSIGN, @2.begin, std::move($1), std::move($3)); MORTAR_DEPTH($$); }
  ;

%%

namespace mortar::yy {

// Names of tokens that describe a class of tokens; every other token name is its spelling and is
// quoted in messages.
static std::string quoted_name(Parser::symbol_kind_type k) {
    std::string name = Parser::symbol_name(k);
    if (name == "identifier" || name == "number" || name == "string literal" || name == "end of file")
        return name;
    return "'" + name + "'";
}

void Parser::report_syntax_error(const context& yyctx) const {
    if (ctx.fatal) return;
    std::vector<symbol_kind_type> expected(YYNTOKENS);
    int n = yyctx.expected_tokens(expected.data(), YYNTOKENS);
    std::string found;
    symbol_kind_type got = yyctx.token();
    if (got == symbol_kind::S_YYEOF) {
        found = "end of file";
    } else if (ctx.last && (got == symbol_kind::S_IDENT || got == symbol_kind::S_NUMBER)) {
        found = fmt::format("{} '{}'", symbol_name(got), ctx.last->text);
    } else if (ctx.last && got == symbol_kind::S_STRING_LIT) {
        found = fmt::format("string {}", ctx.last->text.size() > 40 ? ctx.last->text.substr(0, 37) + "...\"" : ctx.last->text);
    } else {
        found = quoted_name(got);
    }
    auto expects = [&](symbol_kind_type k) {
        return std::find(expected.begin(), expected.begin() + n, k) != expected.begin() + n;
    };
    std::string msg;
    if (n > 0 && n <= 4) {
        std::string list;
        for (int i = 0; i < n; ++i) {
            list += i == 0 ? "" : (i + 1 == n ? " or " : ", ");
            list += quoted_name(expected[i]);
        }
        msg = fmt::format("expected {} but found {}", list, found);
    } else if (expects(symbol_kind::S_SEMI)) {
        // After a complete expression many tokens could follow; the likely one is the ';'.
        msg = fmt::format("expected ';' but found {}", found);
    } else if (expects(symbol_kind::S_RPAREN)) {
        msg = fmt::format("expected ')' but found {}", found);
    } else {
        msg = fmt::format("unexpected {}", found);
    }
    ctx.diags.error(yyctx.location().begin, msg);
}

void Parser::error(const location_type& loc, const std::string& msg) {
    if (!ctx.fatal) ctx.diags.error(loc.begin, msg);
}

}  // namespace mortar::yy
