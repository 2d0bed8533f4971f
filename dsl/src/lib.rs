//! slidewave-dsl: the scenario language (pest grammar, AST with spans, checks, compilation to
//! a `slidewave_core::Scene`).
//!
//! Not written yet: issue 3 builds it. Until then scenes are built in code
//! (`slidewave_core::cases`) and the command line runs those through `slidewave example`.
