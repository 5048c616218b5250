// Sub-blocks: a grid's blocks cut into smaller blocks joined by 1-to-1 connections, the unit a
// distributed run hands to its ranks (par/partition.hpp). Cutting changes no cell: the sub-blocks
// hold the same nodes, so the cells' metrics and, through the halo, the spatial operator's
// residual are the same bits as on the uncut grid.
#pragma once
#include "mesh/grid.hpp"

namespace sg {

// Cuts block ib at node index `at` along direction d (2 ≤ at ≤ cells[d] − 2, so that each side
// keeps the two ghost layers' worth of cells the halo needs): block ib keeps nodes [0, at] and a
// new block, appended, takes [at, cells[d]]. Its patches and the connections on either side of
// them (a block's connections to itself included) are divided between the two, and the two are
// connected across the cut ("<name>_cut").
Grid split_block(const Grid& g, int ib, int d, int at);

// Cuts the blocks until none has more than max_cells cells: the largest block first, across its
// longest direction that allows it, at the multiple of `multiple` nearest its middle (a power of
// two keeps every sub-block coarsenable by the multigrid: 2^(levels − 1)). Blocks that cannot be
// cut further stay as they are.
Grid split_blocks(const Grid& g, long max_cells, int multiple);

// Cuts the largest block, as split_blocks does, until the grid has `count` blocks or none can
// be cut (the sub-blocks of a distributed run: grid.sub_blocks).
Grid split_into(const Grid& g, int count, int multiple);

}  // namespace sg
