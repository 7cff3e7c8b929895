"""What the command-line tests share: reading the one-line fault off stderr."""


def one_line_fault(capsys, command: str, *needles: str) -> str:
    """The captured stderr is exactly one error line of ``command`` holding ``needles``.

    Parameters
    ----------
    capsys : pytest.CaptureFixture
    command : str
        The subcommand, as in the prefix ``rollslip <command>: error: ``.
    *needles : str
        Texts the line must contain.

    Returns
    -------
    str
        The line.
    """
    cap = capsys.readouterr()
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1, cap.err
    assert lines[0].startswith(f"rollslip {command}: error: "), lines[0]
    assert "Traceback" not in cap.err
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]
