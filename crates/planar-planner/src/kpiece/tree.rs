//! The projection planner's tree: its nodes (in the shared node store) and
//! the coarse grid of cells over their projections, each cell with its
//! coverage and score, ordered for the least-covered-first expansion.

use super::*;

/// Grid coordinates of a cell (unused dimensions stay 0).
pub(super) type Coord = [i32; 4];

/// One cell of a tree's grid.
#[derive(Debug)]
pub(super) struct Cell {
    /// Nodes in the cell, oldest first.
    pub(super) motions: Vec<usize>,
    /// How many nodes were added (OMPL's coverage).
    pub(super) coverage: f64,
    pub(super) selections: f64,
    pub(super) score: f64,
    /// Expansion count when it was made.
    pub(super) iteration: usize,
    /// Neighbour cells (along each axis of the grid) that exist.
    pub(super) neighbors: usize,
    /// Bumped at every change: older heap entries are stale.
    pub(super) version: u32,
    /// No live node left.
    pub(super) dead: bool,
}

impl Cell {
    pub(super) fn importance(&self) -> f64 {
        self.score / ((self.neighbors as f64 + 1.0) * self.coverage * self.selections)
    }
}

/// A heap entry: a cell's importance when it was pushed.
#[derive(Debug, PartialEq)]
pub(super) struct Entry {
    pub(super) importance: f64,
    pub(super) cell: usize,
    pub(super) version: u32,
}

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Entry) -> Ordering {
        self.importance
            .total_cmp(&other.importance)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Entry) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// One tree (or forest) with its grid.
#[derive(Debug)]
pub(super) struct Tree {
    pub(super) nodes: Nodes,
    /// The cell of each node.
    pub(super) cell_of: Vec<usize>,
    pub(super) cells: Vec<Cell>,
    pub(super) index: HashMap<Coord, usize>,
    /// Frontier cells (a neighbour missing) and interior ones.
    pub(super) exterior: BinaryHeap<Entry>,
    pub(super) interior: BinaryHeap<Entry>,
    pub(super) exterior_count: usize,
}

/// A tree is its nodes and the grid over them: node storage, cutting and
/// certification come from [`Nodes`].
impl std::ops::Deref for Tree {
    type Target = Nodes;
    fn deref(&self) -> &Nodes {
        &self.nodes
    }
}

impl std::ops::DerefMut for Tree {
    fn deref_mut(&mut self) -> &mut Nodes {
        &mut self.nodes
    }
}

impl Tree {
    pub(super) fn new(dof: usize) -> Tree {
        Tree {
            nodes: Nodes::new(dof),
            cell_of: Vec::new(),
            cells: Vec::new(),
            index: HashMap::new(),
            exterior: BinaryHeap::new(),
            interior: BinaryHeap::new(),
            exterior_count: 0,
        }
    }

    /// Whether a cell is on the frontier (`dims` axes of the grid).
    pub(super) fn is_exterior(&self, c: usize, dims: usize) -> bool {
        self.cells[c].neighbors < 2 * dims
    }

    /// Pushes a cell's current importance into its heap.
    pub(super) fn push(&mut self, c: usize, dims: usize) {
        let cell = &mut self.cells[c];
        cell.version = cell.version.wrapping_add(1);
        let entry = Entry {
            importance: cell.importance(),
            cell: c,
            version: cell.version,
        };
        if self.is_exterior(c, dims) {
            self.exterior.push(entry);
        } else {
            self.interior.push(entry);
        }
    }

    /// Adds a node in the cell at `coord`; a new cell's score falls with
    /// the node's `goal_distance`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn add(
        &mut self,
        q: &[f64],
        parent: Option<usize>,
        certified: bool,
        coord: Coord,
        dims: usize,
        iteration: usize,
        goal_distance: f64,
    ) -> usize {
        let i = self.nodes.add(q, parent, certified);
        let c = match self.index.get(&coord) {
            Some(&c) => {
                let cell = &mut self.cells[c];
                cell.motions.push(i);
                cell.coverage += 1.0;
                if cell.dead {
                    cell.dead = false;
                }
                c
            }
            None => {
                let c = self.cells.len();
                let mut neighbors = 0;
                for axis in 0..dims {
                    for side in [-1, 1] {
                        let mut n = coord;
                        n[axis] += side;
                        if let Some(&m) = self.index.get(&n) {
                            neighbors += 1;
                            let was = self.is_exterior(m, dims);
                            self.cells[m].neighbors += 1;
                            if was && !self.is_exterior(m, dims) {
                                self.exterior_count -= 1;
                            }
                            self.push(m, dims);
                        }
                    }
                }
                self.cells.push(Cell {
                    motions: vec![i],
                    coverage: 1.0,
                    selections: 1.0,
                    score: (1.0 + (iteration as f64).ln_1p()) / (1.0 + goal_distance),
                    iteration,
                    neighbors,
                    version: 0,
                    dead: false,
                });
                self.index.insert(coord, c);
                if self.is_exterior(c, dims) {
                    self.exterior_count += 1;
                }
                c
            }
        };
        self.cell_of.push(c);
        self.push(c, dims);
        i
    }

    /// The best cell of a heap, stale entries dropped.
    pub(super) fn top(&mut self, exterior: bool) -> Option<usize> {
        loop {
            let heap = if exterior {
                &mut self.exterior
            } else {
                &mut self.interior
            };
            let e = heap.peek()?;
            let cell = &self.cells[e.cell];
            if e.version == cell.version && !cell.dead {
                return Some(e.cell);
            }
            heap.pop();
        }
    }

    /// Chooses a cell (the frontier with probability at least
    /// `border`) and a live node in it, recent ones favoured.
    pub(super) fn select(
        &mut self,
        rng: &mut Xoshiro256PlusPlus,
        border: f64,
        dims: usize,
    ) -> Option<(usize, usize)> {
        let cells = self.cells.len().max(1);
        let frac = self.exterior_count as f64 / cells as f64;
        let want_exterior = rng.random::<f64>() < border.max(frac);
        loop {
            let c = match self.top(want_exterior) {
                Some(c) => c,
                None => self.top(!want_exterior)?,
            };
            if self.cells[c].score < f64::EPSILON {
                // Every score has decayed: give them all back their
                // starting scores (OMPL does the same).
                for k in 0..self.cells.len() {
                    let it = self.cells[k].iteration as f64;
                    self.cells[k].score += 1.0 + it.ln_1p();
                    if !self.cells[k].dead {
                        self.push(k, dims);
                    }
                }
                continue;
            }
            // A node of the cell, the newest favoured: half-normal from
            // the end with sigma a third of the count.
            let live: Vec<usize> = self.cells[c]
                .motions
                .iter()
                .copied()
                .filter(|&m| self.alive[m])
                .collect();
            if live.is_empty() {
                self.cells[c].dead = true;
                continue;
            }
            let n = live.len();
            let sigma = (n as f64 - 1.0) / 3.0;
            let back = (normal(rng) * sigma).abs().floor() as usize;
            let m = live[n - 1 - back.min(n - 1)];
            self.cells[c].selections += 1.0;
            self.push(c, dims);
            return Some((c, m));
        }
    }

    /// The live node nearest `q` among `nodes`.
    pub(super) fn nearest_of(
        &self,
        space: &Space,
        q: &[f64],
        nodes: impl Iterator<Item = usize>,
    ) -> Option<usize> {
        let mut best = None;
        let mut best_d = f64::INFINITY;
        for i in nodes {
            if !self.alive[i] {
                continue;
            }
            let d = space.distance2(self.node(i), q);
            if d < best_d {
                best_d = d;
                best = Some(i);
            }
        }
        best
    }
}
