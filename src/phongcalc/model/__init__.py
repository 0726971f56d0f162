"""The model: the effect plan, the one scalar loop, its arithmetics, the batch kernel."""
