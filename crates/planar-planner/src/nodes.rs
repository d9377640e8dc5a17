//! The nodes of a search tree (or forest), as the sampling planners
//! ([`rrt`](crate::rrt), [`kpiece`](crate::kpiece)) keep them: joint
//! vectors in flat storage, each node's parent and children, whether the
//! edge to its parent is certified, and whether the node still hangs on a
//! root through edges not proven blocked.
//!
//! Searches judge motions lazily (sampled configurations); when a branch
//! reaches its goal, [`Nodes::certify`] proves its edges with the collision
//! crate's motion check, root side first, and cuts off the subtree of the
//! first edge that fails, so that the search can go on without it.

use planar_collision::CollisionChecker;

/// Nodes of one tree or forest (several roots).
#[derive(Debug)]
pub(crate) struct Nodes {
    dof: usize,
    q: Vec<f64>,
    /// The parent of each node (`None` for a root).
    pub(crate) parent: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    /// Whether the edge from the parent is proven free (roots: true).
    pub(crate) certified: Vec<bool>,
    /// Whether the node still hangs on a root through edges not proven
    /// blocked.
    pub(crate) alive: Vec<bool>,
}

impl Nodes {
    /// No nodes, of `dof` joints each.
    pub(crate) fn new(dof: usize) -> Nodes {
        Nodes {
            dof,
            q: Vec::new(),
            parent: Vec::new(),
            children: Vec::new(),
            certified: Vec::new(),
            alive: Vec::new(),
        }
    }

    /// How many nodes (cut ones included).
    pub(crate) fn len(&self) -> usize {
        self.parent.len()
    }

    /// The joint vector of node `i`.
    pub(crate) fn node(&self, i: usize) -> &[f64] {
        &self.q[i * self.dof..(i + 1) * self.dof]
    }

    /// Adds a node (a root when `parent` is `None`), returning its index.
    pub(crate) fn add(&mut self, q: &[f64], parent: Option<usize>, certified: bool) -> usize {
        let i = self.len();
        self.q.extend_from_slice(q);
        self.parent.push(parent);
        self.children.push(Vec::new());
        self.certified.push(certified || parent.is_none());
        self.alive.push(true);
        if let Some(p) = parent {
            self.children[p].push(i);
        }
        i
    }

    /// Cuts `i` and its descendants off the tree.
    pub(crate) fn cut(&mut self, i: usize) {
        let mut stack = vec![i];
        while let Some(j) = stack.pop() {
            if self.alive[j] {
                self.alive[j] = false;
                stack.extend_from_slice(&self.children[j]);
            }
        }
    }

    /// The nodes from the root to `i`.
    pub(crate) fn branch(&self, mut i: usize) -> Vec<usize> {
        let mut out = vec![i];
        while let Some(p) = self.parent[i] {
            out.push(p);
            i = p;
        }
        out.reverse();
        out
    }

    /// Certifies the edges from the root to `i`, root side first; the
    /// first that fails is cut off (with its subtree) and `false` returned.
    pub(crate) fn certify(&mut self, checker: &CollisionChecker, i: usize) -> bool {
        self.branch(i)
            .into_iter()
            .all(|j| self.certify_edge(checker, j))
    }

    /// Certifies the one edge from `j`'s parent to `j` (no check where it
    /// is certified already, or `j` is a root); where it fails, `j` is cut
    /// off (with its subtree) and `false` returned.
    pub(crate) fn certify_edge(&mut self, checker: &CollisionChecker, j: usize) -> bool {
        if self.certified[j] {
            return true;
        }
        let Some(p) = self.parent[j] else {
            return true;
        };
        if checker.check_motion(self.node(p), self.node(j)).is_free() {
            self.certified[j] = true;
            true
        } else {
            self.cut(j);
            false
        }
    }
}
