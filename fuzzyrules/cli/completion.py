"""``fuzzyrules completion bash|zsh``: a shell completion script generated from the parser
itself, so it can never list a subcommand or an option the CLI does not have.

Install: ``eval "$(fuzzyrules completion bash)"`` in ``~/.bashrc``, or
``eval "$(fuzzyrules completion zsh)"`` in ``~/.zshrc`` (zsh runs the bash script through its
``bashcompinit``).
"""

from __future__ import annotations

import argparse
import functools

from .common import EXIT_OK

__all__ = ["register", "script"]

def register(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    cp = commands.add_parser(
        "completion", help="print a shell completion script for bash or zsh",
        description="Print a completion script: eval \"$(fuzzyrules completion bash)\" in "
                    "~/.bashrc, or the same with zsh in ~/.zshrc.")
    cp.add_argument("shell", choices=("bash", "zsh"))
    cp.set_defaults(handler=functools.partial(_completion, commands))


def _completion(commands: argparse._SubParsersAction[argparse.ArgumentParser],
                args: argparse.Namespace) -> int:
    args.stdout.write(script(commands, args.shell))
    return EXIT_OK


def _options(parser: argparse.ArgumentParser) -> list[str]:
    return [flag for action in parser._actions for flag in action.option_strings]


def script(commands: argparse._SubParsersAction[argparse.ArgumentParser], shell: str) -> str:
    """The completion script: subcommands, each one's options, the values of options with
    choices, and file names everywhere else."""
    names = sorted(commands.choices)
    cases, values = [], []
    for name in names:
        parser = commands.choices[name]
        cases.append(f'        {name}) opts="{" ".join(_options(parser))}" ;;')
        for action in parser._actions:
            if action.choices is None:
                continue
            words = " ".join(map(str, action.choices))
            # after an option with choices its values; a positional's, after the command
            for before in action.option_strings or [name]:
                values.append(f'        "{name} {before}") '
                              f'COMPREPLY=($(compgen -W "{words}" -- "$cur")); return ;;')
    prelude = "autoload -U +X bashcompinit && bashcompinit\n" if shell == "zsh" else ""
    return f"""{prelude}_fuzzyrules() {{
    local cur=${{COMP_WORDS[COMP_CWORD]}} prev=${{COMP_WORDS[COMP_CWORD-1]}} opts
    if [ "$COMP_CWORD" -eq 1 ]; then
        COMPREPLY=($(compgen -W "{" ".join(names)} --version --help" -- "$cur"))
        return
    fi
    case "${{COMP_WORDS[1]}} $prev" in
{chr(10).join(values)}
    esac
    case "${{COMP_WORDS[1]}}" in
{chr(10).join(cases)}
    esac
    if [[ $cur == -* ]]; then
        COMPREPLY=($(compgen -W "$opts" -- "$cur"))
    else
        COMPREPLY=($(compgen -f -- "$cur"))
    fi
}}
complete -o filenames -F _fuzzyrules fuzzyrules
"""
