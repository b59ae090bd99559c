# Stand-alone thesis figures that need no simulation.


rule bolt_figure:
    output:
        figure=report_if_exists(
            "results/figures/fig02_bolt_monte_carlo.png",
            caption="../report/fig02_bolt_monte_carlo.rst",
            category="Figures",
        ),
        summary="results/figures/fig02_bolt_monte_carlo.csv",
    log:
        "logs/figures/fig02_bolt_monte_carlo.log",
    params:
        bolt=config["bolt"],
    script:
        "../scripts/bolt_figure.py"


rule figures:
    input:
        rules.bolt_figure.output,
