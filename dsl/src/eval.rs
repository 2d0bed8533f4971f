//! Expression evaluation: arithmetic with dimension checks, `let` names, functions.

use crate::Rule;
use crate::error::{Result, ScenarioError};
use crate::units::{Dim, NONE, Quantity, describe, unit};
use pest::iterators::Pair;
use pest::pratt_parser::{Assoc, Op, PrattParser};
use std::collections::HashMap;

/// Names defined by `let`.
pub type Env = HashMap<String, Quantity>;

fn pratt() -> PrattParser<Rule> {
    PrattParser::new()
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg))
        .op(Op::infix(Rule::pow, Assoc::Right))
}

fn span_of(p: &Pair<Rule>) -> std::ops::Range<usize> {
    p.as_span().start()..p.as_span().end()
}

fn err(
    src: &str,
    p: &Pair<Rule>,
    msg: impl Into<String>,
    help: impl Into<String>,
) -> ScenarioError {
    ScenarioError::at(src, span_of(p), msg, Some(help.into()))
}

fn finite(src: &str, p: &Pair<Rule>, q: Quantity) -> Result<Quantity> {
    if q.value.is_finite() {
        Ok(q)
    } else {
        Err(err(
            src,
            p,
            "this expression is not a finite number",
            "check for division by zero, overflow or a function outside its domain",
        ))
    }
}

fn add_dims(a: Dim, b: Dim, sign: i8) -> Option<Dim> {
    let mut out = [0i8; 3];
    for i in 0..3 {
        out[i] = a[i].checked_add(b[i].checked_mul(sign)?)?;
    }
    Some(out)
}

/// Evaluates an `expr` pair.
pub fn eval(src: &str, env: &Env, expr: Pair<Rule>) -> Result<Quantity> {
    let whole = expr.clone();
    let q = pratt()
        .map_primary(|p| primary(src, env, p))
        .map_prefix(|op, rhs| {
            let r = rhs?;
            let _ = op;
            Ok(Quantity {
                value: -r.value,
                dim: r.dim,
            })
        })
        .map_infix(|lhs, op, rhs| {
            let (a, b) = (lhs?, rhs?);
            match op.as_rule() {
                Rule::add | Rule::sub => {
                    if a.dim != b.dim {
                        return Err(err(
                            src,
                            &op,
                            format!("cannot add {} and {}", describe(a.dim), describe(b.dim)),
                            "both sides of + and - need the same units",
                        ));
                    }
                    let v = if op.as_rule() == Rule::add {
                        a.value + b.value
                    } else {
                        a.value - b.value
                    };
                    Ok(Quantity {
                        value: v,
                        dim: a.dim,
                    })
                }
                Rule::mul | Rule::div => {
                    let sign = if op.as_rule() == Rule::mul { 1 } else { -1 };
                    let dim = add_dims(a.dim, b.dim, sign).ok_or_else(|| {
                        err(
                            src,
                            &op,
                            "unit exponent out of range",
                            "simplify the expression",
                        )
                    })?;
                    let v = if sign == 1 {
                        a.value * b.value
                    } else {
                        a.value / b.value
                    };
                    Ok(Quantity { value: v, dim })
                }
                _ => {
                    // power: the exponent must be a plain number; the result's dimension must
                    // have integer exponents.
                    if b.dim != NONE {
                        return Err(err(
                            src,
                            &op,
                            "an exponent must be a plain number",
                            "remove the unit from the exponent",
                        ));
                    }
                    let mut dim = NONE;
                    for (out, &e0) in dim.iter_mut().zip(&a.dim) {
                        let e = e0 as f64 * b.value;
                        if e.fract() != 0.0 || e.abs() > 100.0 {
                            return Err(err(
                                src,
                                &op,
                                format!("{} to the power {} has no unit", describe(a.dim), b.value),
                                "use an integer power of a quantity with units",
                            ));
                        }
                        *out = e as i8;
                    }
                    Ok(Quantity {
                        value: a.value.powf(b.value),
                        dim,
                    })
                }
            }
        })
        .parse(expr.into_inner())?;
    finite(src, &whole, q)
}

fn primary(src: &str, env: &Env, p: Pair<Rule>) -> Result<Quantity> {
    match p.as_rule() {
        Rule::quantity => {
            let mut it = p.clone().into_inner();
            let num = it
                .next()
                .ok_or_else(|| err(src, &p, "missing number", "write a number"))?;
            let value: f64 = num.as_str().parse().map_err(|_| {
                err(
                    src,
                    &num,
                    "not a number",
                    "write a number such as 1.5 or 2e-3",
                )
            })?;
            let (factor, dim) = match it.next() {
                Some(u) => unit(u.as_str()).ok_or_else(|| {
                    err(
                        src,
                        &u,
                        "unknown unit",
                        "units: m cm mm km s ms kg kg/m3 Pa kPa MPa Pa.s m/s m/s2 deg rad",
                    )
                })?,
                None => (1.0, NONE),
            };
            finite(
                src,
                &p,
                Quantity {
                    value: value * factor,
                    dim,
                },
            )
        }
        Rule::ident => env.get(p.as_str()).copied().ok_or_else(|| {
            let mut names: Vec<&String> = env.keys().collect();
            names.sort();
            let known = if names.is_empty() {
                "no names are defined yet; define one with `let name = value` above".to_string()
            } else {
                format!(
                    "defined so far: {}",
                    names
                        .iter()
                        .map(|s| s.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            err(src, &p, format!("undefined name `{}`", p.as_str()), known)
        }),
        Rule::call => call(src, env, p),
        Rule::expr => eval(src, env, p),
        _ => Err(err(
            src,
            &p,
            "unexpected token in an expression",
            "check the expression",
        )),
    }
}

fn call(src: &str, env: &Env, p: Pair<Rule>) -> Result<Quantity> {
    let mut it = p.clone().into_inner();
    let name = it
        .next()
        .ok_or_else(|| err(src, &p, "missing function name", "name a function"))?;
    let args: Vec<(Pair<Rule>, Quantity)> = it
        .map(|a| {
            let q = eval(src, env, a.clone())?;
            Ok((a, q))
        })
        .collect::<Result<_>>()?;
    let want = |n: usize| -> Result<()> {
        if args.len() == n {
            Ok(())
        } else {
            Err(err(
                src,
                &p,
                format!(
                    "`{}` takes {n} argument(s), got {}",
                    name.as_str(),
                    args.len()
                ),
                "check the call",
            ))
        }
    };
    let plain = |i: usize| -> Result<f64> {
        let (a, q) = &args[i];
        if q.dim != NONE {
            return Err(err(
                src,
                a,
                format!(
                    "`{}` needs a plain number (or an angle), got {}",
                    name.as_str(),
                    describe(q.dim)
                ),
                "angles: write deg or rad",
            ));
        }
        Ok(q.value)
    };
    let q = match name.as_str() {
        "sin" | "cos" | "tan" | "exp" | "ln" => {
            want(1)?;
            let x = plain(0)?;
            let v = match name.as_str() {
                "sin" => x.sin(),
                "cos" => x.cos(),
                "tan" => x.tan(),
                "exp" => x.exp(),
                _ => x.ln(),
            };
            Quantity {
                value: v,
                dim: NONE,
            }
        }
        "sqrt" => {
            want(1)?;
            let q = args[0].1;
            if q.dim.iter().any(|e| e % 2 != 0) {
                return Err(err(
                    src,
                    &args[0].0,
                    format!("the square root of {} has no unit", describe(q.dim)),
                    "take the root of a squared quantity",
                ));
            }
            Quantity {
                value: q.value.sqrt(),
                dim: q.dim.map(|e| e / 2),
            }
        }
        "abs" => {
            want(1)?;
            Quantity {
                value: args[0].1.value.abs(),
                dim: args[0].1.dim,
            }
        }
        "min" | "max" => {
            if args.is_empty() {
                return Err(err(
                    src,
                    &p,
                    format!("`{}` needs at least one argument", name.as_str()),
                    "min(a, b)",
                ));
            }
            let dim = args[0].1.dim;
            let mut v = args[0].1.value;
            for (a, q) in &args[1..] {
                if q.dim != dim {
                    return Err(err(
                        src,
                        a,
                        "min and max need arguments of the same units",
                        "convert them to the same kind of quantity",
                    ));
                }
                v = if name.as_str() == "min" {
                    v.min(q.value)
                } else {
                    v.max(q.value)
                };
            }
            Quantity { value: v, dim }
        }
        other => {
            return Err(err(
                src,
                &name,
                format!("unknown function `{other}`"),
                "functions: sin cos tan sqrt abs min max exp ln",
            ));
        }
    };
    finite(src, &p, q)
}
