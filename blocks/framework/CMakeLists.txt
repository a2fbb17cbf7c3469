# Layer 2: the framework core (Block, ports, Context, DiagramBuilder, Diagram, Simulator, SignalLogger,
# WorkerPool). Every .cpp of the folder is a source (idlearn_library globs them).
idlearn_library(framework blocks/framework)
target_link_libraries(idlearn_framework PUBLIC idlearn_solvers)
