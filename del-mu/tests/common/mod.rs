//! The fixture the grid tests share: the report's three worlds as the carrier sees them.

use del_core::{Formula, KripkeModel, ModelBuilder, Vocabulary, WorldId};
use std::sync::Arc;

/// Three worlds: bay t2 is open in w0 and w1, shut in w2; the carrier tells w0 apart and
/// cannot tell w1 from w2, so it knows t2 open in w0 only. `designated` lists the designated
/// worlds by index. Returns the model and K_carrier open(t2).
pub fn carrier_worlds(designated: &[usize]) -> (KripkeModel, Formula) {
    let mut v = Vocabulary::new();
    let carrier = v.add_agent("carrier").unwrap();
    let open = v.add_atom("open", &["t2"]).unwrap();
    let mut b = ModelBuilder::new(Arc::new(v));
    let w0 = b.add_world([open]);
    let w1 = b.add_world([open]);
    let w2 = b.add_world([]);
    b.add_class(carrier, &[w0]);
    b.add_class(carrier, &[w1, w2]);
    for &w in designated {
        b.designate(WorldId::new(w));
    }
    (
        b.build().unwrap(),
        Formula::knows(carrier, Formula::atom(open)),
    )
}
