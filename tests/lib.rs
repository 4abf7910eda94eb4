//! System tests: FMUs loaded as a foreign host would.
