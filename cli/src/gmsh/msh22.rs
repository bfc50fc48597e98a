//! The sections of MSH 2.2 (also 2.0/2.1): `$Nodes` and `$Elements`, one
//! per line with the physical group as the element's first tag.

use super::lexer::{Lexer, parse_tok};
use super::parser::{Parser, cap};
use crate::Error;

impl Parser {
    pub(super) fn nodes2(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let n: usize = lx.num("the number of nodes")?;
        for _ in 0..n {
            let tag: u64 = lx.num("a node tag")?;
            let line = lx.line;
            self.add_node(lx, tag, line)?;
            let p = [lx.coord("x")?, lx.coord("y")?, lx.coord("z")?];
            if let Some(c) = self.coords.last_mut() {
                *c = p;
            }
        }
        Ok(())
    }

    pub(super) fn elements2(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let n: usize = lx.num("the number of elements")?;
        self.tets.reserve(cap(n));
        for _ in 0..n {
            let tok = lx.line_tokens("an element")?;
            let tag: u64 = parse_tok(lx, tok.first(), "an element tag")?;
            let ty: u32 = parse_tok(lx, tok.get(1), "an element type")?;
            let ntags: usize = parse_tok(lx, tok.get(2), "the number of tags")?;
            let physical: i32 = if ntags > 0 {
                parse_tok(lx, tok.get(3), "a physical tag")?
            } else {
                0
            };
            let start = 3usize.saturating_add(ntags);
            if start > tok.len() {
                return Err(lx.err(format!("element {tag}: line too short for {ntags} tags")));
            }
            self.element(lx, ty, tag, &tok[start..], physical)?;
        }
        Ok(())
    }
}
