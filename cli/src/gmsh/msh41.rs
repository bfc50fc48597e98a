//! The sections of MSH 4.1: `$Entities` (the physical group of each volume),
//! `$Nodes` and `$Elements` in entity blocks.

use super::lexer::{Lexer, parse_tok};
use super::parser::{Parser, cap};
use crate::Error;

impl Parser {
    pub(super) fn entities(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let counts: [usize; 4] = [
            lx.num("the number of points")?,
            lx.num("the number of curves")?,
            lx.num("the number of surfaces")?,
            lx.num("the number of volumes")?,
        ];
        for (dim, &count) in counts.iter().enumerate() {
            for _ in 0..count {
                let tag: i32 = lx.num("an entity tag")?;
                let nbox = if dim == 0 { 3 } else { 6 };
                for _ in 0..nbox {
                    lx.num::<f64>("an entity bounding box")?;
                }
                let nphys: usize = lx.num("the number of physical tags")?;
                let mut first = None;
                for _ in 0..nphys {
                    let p: i32 = lx.num("a physical tag")?;
                    first.get_or_insert(p);
                }
                if dim == 3 {
                    self.volume_physical.insert(tag, first.unwrap_or(0));
                }
                if dim > 0 {
                    let nb: usize = lx.num("the number of bounding entities")?;
                    for _ in 0..nb {
                        lx.num::<i32>("a bounding entity tag")?;
                    }
                }
            }
        }
        Ok(())
    }

    pub(super) fn nodes41(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let blocks: usize = lx.num("the number of node blocks")?;
        let total: usize = lx.num("the number of nodes")?;
        lx.num::<u64>("the minimum node tag")?;
        lx.num::<u64>("the maximum node tag")?;
        self.coords.reserve(cap(total));
        for _ in 0..blocks {
            let dim: usize = lx.num("an entity dimension")?;
            lx.num::<i32>("an entity tag")?;
            let parametric: u8 = lx.num("the parametric flag")?;
            let n: usize = lx.num("the number of nodes in the block")?;
            if dim > 3 || parametric > 1 {
                return Err(lx.err("bad node block header"));
            }
            let first = self.coords.len();
            for _ in 0..n {
                let tag: u64 = lx.num("a node tag")?;
                let line = lx.line;
                self.add_node(lx, tag, line)?;
            }
            for i in 0..n {
                let p = [lx.coord("x")?, lx.coord("y")?, lx.coord("z")?];
                if parametric == 1 {
                    for _ in 0..dim {
                        lx.num::<f64>("a parametric coordinate")?;
                    }
                }
                self.coords[first + i] = p;
                self.node_line[first + i] = lx.line;
            }
        }
        if self.coords.len() != total {
            return Err(lx.err(format!(
                "`$Nodes` announced {total} nodes but has {}",
                self.coords.len()
            )));
        }
        Ok(())
    }

    pub(super) fn elements41(&mut self, lx: &mut Lexer) -> Result<(), Error> {
        let blocks: usize = lx.num("the number of element blocks")?;
        let total: usize = lx.num("the number of elements")?;
        lx.num::<u64>("the minimum element tag")?;
        lx.num::<u64>("the maximum element tag")?;
        self.tets.reserve(cap(total));
        let mut count = 0usize;
        for _ in 0..blocks {
            let head = lx.line_tokens("an element block header")?;
            let dim: i32 = parse_tok(lx, head.first(), "an entity dimension")?;
            let entity: i32 = parse_tok(lx, head.get(1), "an entity tag")?;
            let ty: u32 = parse_tok(lx, head.get(2), "an element type")?;
            let n: usize = parse_tok(lx, head.get(3), "the number of elements in the block")?;
            if head.len() != 4 {
                return Err(lx.err("element block header must have 4 numbers"));
            }
            let group = if dim == 3 {
                self.volume_physical.get(&entity).copied().unwrap_or(0)
            } else {
                0
            };
            for _ in 0..n {
                let tok = lx.line_tokens("an element")?;
                let tag: u64 = parse_tok(lx, tok.first(), "an element tag")?;
                self.element(lx, ty, tag, &tok[1..], group)?;
                count += 1;
            }
        }
        if count != total {
            return Err(lx.err(format!("`$Elements` announced {total} elements but has {count}")));
        }
        Ok(())
    }
}
