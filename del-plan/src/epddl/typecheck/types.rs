//! The type hierarchy of a task: EPDDL's reserved types and the domain's own.

use rustc_hash::FxHashMap;

use crate::epddl::source::Span;

/// Identifies a type in a [`TypeTable`].
#[repr(transparent)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TypeId(u32);

impl TypeId {
    /// The position of the type in its table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A type as the checker sees a typed element: the set of primitive types of an `either`
/// (a single type is a one-element set).
pub type TypeSet = Vec<TypeId>;

#[derive(Clone, Debug)]
struct TypeInfo {
    name: String,
    parent: Option<TypeId>,
    /// Where the domain declares it; `None` for reserved types.
    span: Option<Span>,
    specializable: bool,
}

/// The types of a task, with their parents.
///
/// The reserved hierarchy is `entity > {object, agent, agent-group}` plus the separate roots
/// `world`, `event` and `obs-type`, which cannot be specialised. A domain type without a parent
/// is a subtype of `object`.
#[derive(Clone, Debug)]
pub struct TypeTable {
    types: Vec<TypeInfo>,
    by_name: FxHashMap<String, TypeId>,
}

/// Reserved type ids, in the order [`TypeTable::new`] creates them.
impl TypeTable {
    /// `entity`, the root of objects, agents and agent groups.
    pub const ENTITY: TypeId = TypeId(0);
    /// `object`.
    pub const OBJECT: TypeId = TypeId(1);
    /// `agent`.
    pub const AGENT: TypeId = TypeId(2);
    /// `agent-group`.
    pub const AGENT_GROUP: TypeId = TypeId(3);
    /// `world`, the type of world names and world variables in explicit initial states.
    pub const WORLD: TypeId = TypeId(4);
    /// `event`, the type of event variables in action types.
    pub const EVENT: TypeId = TypeId(5);
    /// `obs-type`, the type of observability types.
    pub const OBS_TYPE: TypeId = TypeId(6);

    /// A table holding only the reserved types.
    pub fn new() -> Self {
        let mut table = TypeTable {
            types: Vec::new(),
            by_name: FxHashMap::default(),
        };
        let reserved: [(&str, Option<TypeId>, bool); 7] = [
            ("entity", None, true),
            ("object", Some(Self::ENTITY), true),
            ("agent", Some(Self::ENTITY), true),
            ("agent-group", Some(Self::ENTITY), true),
            ("world", None, false),
            ("event", None, false),
            ("obs-type", None, false),
        ];
        for (name, parent, specializable) in reserved {
            table.push(name.to_string(), parent, None, specializable);
        }
        table
    }

    fn push(
        &mut self,
        name: String,
        parent: Option<TypeId>,
        span: Option<Span>,
        specializable: bool,
    ) -> TypeId {
        let id = TypeId(self.types.len() as u32);
        self.by_name.insert(name.clone(), id);
        self.types.push(TypeInfo {
            name,
            parent,
            span,
            specializable,
        });
        id
    }

    /// Adds a domain type (its parent is set later with [`TypeTable::set_parent`]).
    pub(crate) fn add(&mut self, name: &str, span: Span) -> TypeId {
        self.push(name.to_string(), Some(Self::OBJECT), Some(span), true)
    }

    pub(crate) fn set_parent(&mut self, id: TypeId, parent: TypeId) {
        self.types[id.index()].parent = Some(parent);
    }

    /// The type called `name`.
    pub fn get(&self, name: &str) -> Option<TypeId> {
        self.by_name.get(name).copied()
    }

    /// The name of `id`.
    pub fn name(&self, id: TypeId) -> &str {
        &self.types[id.index()].name
    }

    /// The parent of `id` (`None` for roots).
    pub fn parent(&self, id: TypeId) -> Option<TypeId> {
        self.types[id.index()].parent
    }

    /// Where the domain declares `id` (`None` for reserved types).
    pub fn span(&self, id: TypeId) -> Option<Span> {
        self.types[id.index()].span
    }

    /// Whether `id` may have subtypes.
    pub fn is_specializable(&self, id: TypeId) -> bool {
        self.types[id.index()].specializable
    }

    /// Number of types, reserved ones included.
    pub fn len(&self) -> usize {
        self.types.len()
    }

    /// Whether the table is empty (it never is: the reserved types are always there).
    pub fn is_empty(&self) -> bool {
        self.types.is_empty()
    }

    /// All type ids.
    pub fn ids(&self) -> impl Iterator<Item = TypeId> {
        (0..self.types.len() as u32).map(TypeId)
    }

    /// Whether `sub` is `sup` or one of its descendants.
    ///
    /// # Complexity
    ///
    /// O(depth of the hierarchy); the walk is bounded by the number of types, so a cyclic
    /// hierarchy (which the checker reports) cannot loop forever.
    pub fn is_subtype(&self, sub: TypeId, sup: TypeId) -> bool {
        let mut current = Some(sub);
        for _ in 0..=self.types.len() {
            match current {
                Some(t) if t == sup => return true,
                Some(t) => current = self.parent(t),
                None => return false,
            }
        }
        false
    }

    /// Whether every primitive type of `actual` is a subtype of some primitive of `formal`.
    pub fn is_compatible(&self, actual: &[TypeId], formal: &[TypeId]) -> bool {
        actual
            .iter()
            .all(|&a| formal.iter().any(|&f| self.is_subtype(a, f)))
    }

    /// `t` or `(either t1 t2)`, for messages.
    pub fn describe(&self, set: &[TypeId]) -> String {
        match set {
            [one] => self.name(*one).to_string(),
            many => {
                let names: Vec<_> = many.iter().map(|&t| self.name(t)).collect();
                format!("(either {})", names.join(" "))
            }
        }
    }
}

impl Default for TypeTable {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::epddl::SourceMap;

    #[test]
    fn reserved_hierarchy_and_either_compatibility() {
        let mut sources = SourceMap::new();
        let file = sources.add("t", "");
        let span = Span {
            file,
            start: 0,
            end: 0,
            line: 1,
            col: 1,
        };
        let mut table = TypeTable::new();
        let block = table.add("block", span);
        let room = table.add("room", span);
        assert!(table.is_subtype(block, TypeTable::OBJECT));
        assert!(table.is_subtype(block, TypeTable::ENTITY));
        assert!(!table.is_subtype(TypeTable::AGENT, TypeTable::OBJECT));
        assert!(!table.is_subtype(TypeTable::WORLD, TypeTable::ENTITY));
        assert!(table.is_compatible(&[block, room], &[TypeTable::OBJECT]));
        assert!(!table.is_compatible(&[block, TypeTable::AGENT], &[TypeTable::OBJECT]));
        assert!(table.is_compatible(&[room], &[block, room]));
        assert_eq!(table.describe(&[block, room]), "(either block room)");
    }
}
