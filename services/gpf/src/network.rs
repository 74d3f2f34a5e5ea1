//! The map network (thesis 1.5): landmarks are vertices, relative states are edges.
//!
//! [`MapNetwork`] keeps a spanning forest incrementally as states appear (union-find,
//! O(alpha) per new state). An edge that joins two trees becomes a tree edge; an edge
//! inside one tree is a chord, and chord + tree path is its fundamental cycle. The
//! fundamental cycles of the chords form an independent cycle basis of exactly
//! `E - V + c` loops (c = number of components), the "map management" the thesis left
//! to future work (7.3.1). Tree edges never change once made, so a chord's cycle is
//! stable over time.

use std::collections::HashMap;

use crate::observation::LandmarkId;

/// A path or loop through the network: `(edge index, sign)`, sign +1 when the edge
/// `(i, j)` is traversed from i to j (adding `p_r(i,j)`), -1 the other way.
pub type SignedPath = Vec<(usize, f64)>;

/// Incremental spanning forest over the map network.
#[derive(Clone, Debug, Default)]
pub struct MapNetwork {
    node_of: HashMap<LandmarkId, usize>,
    ids: Vec<LandmarkId>,
    uf_parent: Vec<usize>,
    uf_rank: Vec<u8>,
    /// per node: (neighbour node, edge index) over tree edges only
    tree_adj: Vec<Vec<(usize, usize)>>,
    /// per edge: (node of i, node of j)
    edges: Vec<(usize, usize)>,
    /// per edge: whether it is a tree edge
    is_tree: Vec<bool>,
    chords: Vec<usize>,
}

/// A rooted view of the spanning forest: parent pointers and depths, for tree paths.
#[derive(Clone, Debug)]
pub struct RootedForest {
    /// per node: (parent node, edge to parent, sign of traversing it child -> parent)
    parent: Vec<Option<(usize, usize, f64)>>,
    depth: Vec<usize>,
    root: Vec<usize>,
}

impl MapNetwork {
    /// An empty network.
    pub fn new() -> Self {
        Self::default()
    }

    /// Builds a network from edges in the given order (as [`MapNetwork::add_edge`]).
    pub fn from_edges<I: IntoIterator<Item = (LandmarkId, LandmarkId)>>(edges: I) -> Self {
        let mut n = Self::new();
        for (i, j) in edges {
            n.add_edge(i, j);
        }
        n
    }

    fn node(&mut self, id: LandmarkId) -> usize {
        if let Some(&k) = self.node_of.get(&id) {
            return k;
        }
        let k = self.ids.len();
        self.node_of.insert(id, k);
        self.ids.push(id);
        self.uf_parent.push(k);
        self.uf_rank.push(0);
        self.tree_adj.push(Vec::new());
        k
    }

    fn find(&mut self, mut a: usize) -> usize {
        while self.uf_parent[a] != a {
            let g = self.uf_parent[self.uf_parent[a]];
            self.uf_parent[a] = g;
            a = g;
        }
        a
    }

    /// Adds edge number `self.edge_count()` between landmarks `i` and `j`; returns true
    /// if it became a tree edge, false if it is a chord (it closes a fundamental cycle).
    pub fn add_edge(&mut self, i: LandmarkId, j: LandmarkId) -> bool {
        let a = self.node(i);
        let b = self.node(j);
        let e = self.edges.len();
        self.edges.push((a, b));
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            self.is_tree.push(false);
            self.chords.push(e);
            return false;
        }
        // union by rank
        match self.uf_rank[ra].cmp(&self.uf_rank[rb]) {
            std::cmp::Ordering::Less => self.uf_parent[ra] = rb,
            std::cmp::Ordering::Greater => self.uf_parent[rb] = ra,
            std::cmp::Ordering::Equal => {
                self.uf_parent[rb] = ra;
                self.uf_rank[ra] = self.uf_rank[ra].saturating_add(1);
            }
        }
        self.tree_adj[a].push((b, e));
        self.tree_adj[b].push((a, e));
        self.is_tree.push(true);
        true
    }

    /// Number of landmarks (vertices).
    pub fn vertex_count(&self) -> usize {
        self.ids.len()
    }

    /// Number of relative states (edges).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Number of connected components.
    pub fn component_count(&self) -> usize {
        // V - (tree edges)
        self.ids.len() - (self.edges.len() - self.chords.len())
    }

    /// The chords, in the order they appeared.
    pub fn chords(&self) -> &[usize] {
        &self.chords
    }

    /// Whether edge `e` is a tree edge.
    pub fn is_tree_edge(&self, e: usize) -> bool {
        self.is_tree.get(e).copied().unwrap_or(false)
    }

    /// Landmark ids in order of appearance.
    pub fn landmarks(&self) -> &[LandmarkId] {
        &self.ids
    }

    /// Roots each tree of the forest (at its earliest landmark) for path queries. O(V).
    pub fn rooted(&self) -> RootedForest {
        let n = self.ids.len();
        let mut parent = vec![None; n];
        let mut depth = vec![0usize; n];
        let mut root = vec![usize::MAX; n];
        let mut queue = std::collections::VecDeque::new();
        for r in 0..n {
            if root[r] != usize::MAX {
                continue;
            }
            root[r] = r;
            queue.push_back(r);
            while let Some(a) = queue.pop_front() {
                for &(b, e) in &self.tree_adj[a] {
                    if root[b] == usize::MAX {
                        root[b] = r;
                        depth[b] = depth[a] + 1;
                        // traversing e from b (child) to a (parent)
                        let sign = if self.edges[e].0 == b { 1.0 } else { -1.0 };
                        parent[b] = Some((a, e, sign));
                        queue.push_back(b);
                    }
                }
            }
        }
        RootedForest {
            parent,
            depth,
            root,
        }
    }

    /// The signed tree path from landmark `from` to landmark `to`, or `None` if either
    /// is unknown or they are in different trees.
    pub fn tree_path(
        &self,
        forest: &RootedForest,
        from: LandmarkId,
        to: LandmarkId,
    ) -> Option<SignedPath> {
        let a = *self.node_of.get(&from)?;
        let b = *self.node_of.get(&to)?;
        forest.path(a, b)
    }

    /// The fundamental cycles of all chords: exactly `E - V + c` independent loops.
    pub fn fundamental_cycles(&self) -> Vec<SignedPath> {
        let forest = self.rooted();
        let mut loops = Vec::with_capacity(self.chords.len());
        for &e in &self.chords {
            let (a, b) = self.edges[e];
            // chord a -> b (sign +1), then the tree path back from b to a
            if let Some(mut back) = forest.path(b, a) {
                let mut l = vec![(e, 1.0)];
                l.append(&mut back);
                loops.push(l);
            }
        }
        loops
    }
}

impl RootedForest {
    /// Signed path between nodes `a` and `b` through the tree (None if not connected).
    fn path(&self, a: usize, b: usize) -> Option<SignedPath> {
        if self.root.get(a)? != self.root.get(b)? {
            return None;
        }
        let mut up_a = Vec::new(); // from a upward: traversed child -> parent
        let mut down_b = Vec::new(); // from b upward, later reversed
        let (mut x, mut y) = (a, b);
        while self.depth[x] > self.depth[y] {
            let (p, e, s) = self.parent[x]?;
            up_a.push((e, s));
            x = p;
        }
        while self.depth[y] > self.depth[x] {
            let (p, e, s) = self.parent[y]?;
            down_b.push((e, -s));
            y = p;
        }
        while x != y {
            let (px, ex, sx) = self.parent[x]?;
            up_a.push((ex, sx));
            x = px;
            let (py, ey, sy) = self.parent[y]?;
            down_b.push((ey, -sy));
            y = py;
        }
        down_b.reverse();
        up_a.extend(down_b);
        Some(up_a)
    }
}
