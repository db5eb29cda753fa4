# nicobench::datasets - the 108-column schema and the HDF5 dataset reader and writer.
