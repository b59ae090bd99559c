"""stochbuck: stochastic multibody reproduction of a population study of driver rib fractures."""

__version__ = "0.1.0"
