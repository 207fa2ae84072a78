# edges and texture layer drawing; owned by the branches (see layer.h)
