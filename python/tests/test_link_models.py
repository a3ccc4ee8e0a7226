"""Link models written in Python: the paper's law in numpy gives the built-in model's results
exactly (the medium's own keyed draws decide against the PDR either way), and bad answers are clear
exceptions."""

import numpy as np
import pytest

import mcswarm


class PaperLaw:
    """PDR = pdr_max / (1 + ((d - d0) k)^2) beyond d0, as the built-in paper model computes it."""

    def __init__(self, ctx, k=0.5, pdr_max=0.95, d0=0.5):
        self.nodes, self.dropoff, self.pdr_max, self.d0 = ctx.node_count, 1.0 / k, pdr_max, d0
        self.calls = 0

    def delivery_probabilities(self, tick, sender, positions):
        self.calls += 1
        offset = positions - positions[sender]
        distance = np.sqrt(offset[:, 0] * offset[:, 0] + offset[:, 1] * offset[:, 1])
        x = (distance - self.d0) / self.dropoff
        return np.where(distance < self.d0, self.pdr_max, self.pdr_max / (1.0 + x * x))


def test_the_paper_law_in_python_gives_the_built_in_models_results_exactly():
    built_in = mcswarm.run(policy="mixed", k=0.5, seed=2, duration=300)
    python = mcswarm.run(policy="mixed", seed=2, duration=300, link=PaperLaw)
    assert python.equals(built_in)
    assert built_in.messages_expired.iloc[-1] > 0  # losses happened, so the PDRs mattered


def test_the_model_is_asked_once_per_transmission_with_the_positions_after_motion():
    models = []

    def make(ctx):
        assert ctx.node_count == 10 and ctx.seed == 3
        models.append(PaperLaw(ctx))
        return models[-1]

    simulation = mcswarm.Simulation(seed=3, duration=10, link=make)
    simulation.run()
    assert 900 <= models[0].calls <= 1000  # one slot owner per tick sends (a payload or a no-op)


def test_a_copy_with_a_python_link_model_has_the_same_future():
    original = mcswarm.Simulation(seed=4, duration=60, link=PaperLaw)
    original.step(2000)
    branch = original.copy()
    original.run()
    branch.run()
    assert original.series().equals(branch.series())


class Returns:
    def __init__(self, answer):
        self.answer = answer

    def __call__(self, ctx):
        return self

    def delivery_probabilities(self, tick, sender, positions):
        return self.answer(len(positions), sender)


@pytest.mark.parametrize("answer, error, message", [
    (lambda n, s: np.ones(n - 1), ValueError, r"returned 9 values in 1 dimension\(s\), expected one per node \(10\)"),
    (lambda n, s: np.ones((n, 1)), ValueError, "in 2 dimension"),
    (lambda n, s: np.full(n, 1.5), ValueError, r"the delivery probability from node\d to node\d is 1.5, not in \[0, 1\]"),
    (lambda n, s: np.full(n, np.nan), ValueError, "is nan, not in"),
    (lambda n, s: "always", TypeError, "returned str, not an array of numbers"),
])
def test_a_wrong_answer_is_a_clear_exception(answer, error, message):
    with pytest.raises(error, match=message):
        mcswarm.run(duration=1, link=Returns(answer))
    assert len(mcswarm.run(duration=2)) == 2


def test_an_exception_inside_a_link_model_reaches_the_caller_with_a_note():
    def broken(n, sender):
        raise ArithmeticError("fading table missing")

    with pytest.raises(ArithmeticError) as raised:
        mcswarm.run(duration=1, link=Returns(broken))
    assert any(note.startswith("raised by link model") for note in raised.value.__notes__)
    with pytest.raises(TypeError, match="has no delivery_probabilities"):
        mcswarm.run(duration=1, link=lambda ctx: object())
