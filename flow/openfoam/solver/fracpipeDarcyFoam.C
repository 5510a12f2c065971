/*---------------------------------------------------------------------------*\
Application
    fracpipeDarcyFoam

Description
    Slightly compressible single-phase Darcy flow (fracpipe, DESIGN.md 5):

        phi c_t dp/dt = div(K/mu grad p) + q_wells

    with a diagonal permeability K = (kx ky kz) (volVectorField, m^2), porosity
    (volScalarField) and p (Pa) read from the start time folder, mu and c_t from
    constant/transportProperties, and Peaceman wells from constant/wells (see
    wells.H). Backward Euler; two-point fluxes with distance-weighted harmonic
    face permeabilities (the same discretisation as fracpipe's built-in solver);
    no-flow outer boundaries (zeroGradient p). BHP wells are implicit; a
    single-cell rate well is an exact source; a multi-cell rate well solves for
    its flowing pressure by superposition (one extra solve per such well, done
    once while the time step stays the same).

    Writes per step postProcessing/wells.csv (time,well,mode,rate,bhp; rate in
    m^3/s, injection positive) and postProcessing/balance.csv
    (time,accumulation,injected,relative_error), both with 17 digits. A
    restart (startFrom latestTime) keeps the rows up to the start time and
    appends.

    Runs serial or in parallel (decomposePar, then mpirun -np N
    fracpipeDarcyFoam -parallel, then reconstructPar): each well completion
    lives on one processor (wells.H), well rates, flowing pressures and the
    mass balance are reduced over the processors, the face coefficients on
    processor boundaries are the same harmonic averages as on internal faces,
    and the master alone writes postProcessing/ in the case folder (not in
    processorN/), with the same rows as a serial run.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "zeroGradientFvPatchFields.H"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "wells.H"

// Keeps the header and the rows whose first column is at most tKeep, drops the rest
// (rows written after the time a restart starts from), and reopens for appending.
static void openLog
(
    std::ofstream& os,
    const fileName& path,
    const std::string& header,
    scalar tKeep
)
{
    std::vector<std::string> kept;
    {
        std::ifstream in(path);
        std::string line;
        bool first = true;
        while (std::getline(in, line))
        {
            if (first)
            {
                first = false;
                continue;
            }
            std::istringstream ls(line);
            double t = 0;
            ls >> t;
            if (ls && t <= tKeep)
            {
                kept.push_back(line);
            }
        }
    }
    os.open(path, std::ios::out | std::ios::trunc);
    os << header << '\n';
    for (const std::string& l : kept)
    {
        os << l << '\n';
    }
    os << std::setprecision(17);
}

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Slightly compressible single-phase Darcy flow with Peaceman wells"
        " (fracpipe)."
    );

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createFields.H"

    // Sums of per-processor contributions (a no-op in a serial run).
    auto sumAll = [](scalarList& v)
    {
        Pstream::listCombineGather(v, plusEqOp<scalar>());
        Pstream::listCombineScatter(v);
    };

    List<DarcyWell> wells = readWells(mesh, K, mu.value());
    const scalarField& V = mesh.V();

    // Constant well terms (per unit volume): implicit coefficients of every BHP well
    // and multi-cell rate well, explicit sources of BHP wells and single-cell rate
    // wells.
    volScalarField::Internal wellSp
    (
        IOobject("wellSp", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(inv(dimPressure*dimTime), Zero)
    );
    volScalarField::Internal wellSu
    (
        IOobject("wellSu", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(inv(dimTime), Zero)
    );
    DynamicList<label> multiRate;
    forAll(wells, wi)
    {
        const DarcyWell& w = wells[wi];
        if (w.cells.size())
        {
            // Pout: in parallel every processor names its own (local) cells.
            Pout<< "Well " << w.name << ": " << (w.rateControl ? "rate " : "bhp ")
                << w.value << ", cells " << w.cells << ", WI/mu " << w.lambda << endl;
        }
        if (w.rateControl && w.nCells == 1)
        {
            if (w.cells.size())
            {
                wellSu[w.cells[0]] += w.value/V[w.cells[0]];
            }
            continue;
        }
        forAll(w.cells, i)
        {
            const label c = w.cells[i];
            wellSp[c] += w.lambda[i]/V[c];
            if (!w.rateControl)
            {
                wellSu[c] += w.lambda[i]*w.value/V[c];
            }
        }
        if (w.rateControl)
        {
            multiRate.append(wi);
        }
    }

    auto assemble = [&](volScalarField& f)
    {
        return tmp<fvScalarMatrix>
        (
            fvm::Sp(storage/runTime.deltaT(), f)
          - fvm::laplacian(Tf, f)
          + fvm::Sp(wellSp, f)
        );
    };

    // Responses of p to a unit flowing pressure of each multi-cell rate well.
    PtrList<volScalarField> response(multiRate.size());
    scalar responseDeltaT = -1;

    // postProcessing/ of the case folder (globalPath: not processorN/ in parallel),
    // written by the master only.
    const bool writer = Pstream::master();
    const fileName postDir = runTime.globalPath()/"postProcessing";
    const scalar tKeep = runTime.value() + 0.5*runTime.deltaTValue();
    std::ofstream wellsCsv;
    std::ofstream balanceCsv;
    if (writer)
    {
        mkDir(postDir);
        openLog(wellsCsv, postDir/"wells.csv", "time,well,mode,rate,bhp", tKeep);
        openLog
        (
            balanceCsv, postDir/"balance.csv",
            "time,accumulation,injected,relative_error", tKeep
        );
    }

    Info<< "\nStarting time loop\n" << endl;
    while (runTime.loop())
    {
        Info<< "Time = " << runTime.timeName() << nl;
        const scalar dt = runTime.deltaTValue();

        // assemble -> solve (pressure with rate wells at p_w = 0, then responses)
        fvScalarMatrix pEqn(assemble(p) == storage/runTime.deltaT()*p.oldTime()() + wellSu);
        pEqn.solve(mesh.solverDict("p"));

        if (multiRate.size() && responseDeltaT != dt)
        {
            forAll(multiRate, r)
            {
                const DarcyWell& w = wells[multiRate[r]];
                response.set
                (
                    r,
                    new volScalarField
                    (
                        IOobject("response_" + w.name, runTime.timeName(), mesh),
                        mesh,
                        dimensionedScalar(dimPressure, Zero),
                        zeroGradientFvPatchScalarField::typeName
                    )
                );
                volScalarField::Internal rhs
                (
                    IOobject("rhs", runTime.timeName(), mesh),
                    mesh,
                    dimensionedScalar(inv(dimTime), Zero)
                );
                forAll(w.cells, i)
                {
                    rhs[w.cells[i]] = w.lambda[i]/V[w.cells[i]];
                }
                fvScalarMatrix gEqn(assemble(response[r]) == rhs);
                gEqn.solve(mesh.solverDict("p"));
            }
            responseDeltaT = dt;
        }
        if (multiRate.size())
        {
            // sum_c lambda_c (pw_r - p0_c - sum_s pw_s g_s,c) = Q_r for each rate well r
            // (the sums over cells of every processor: packed, reduced, unpacked)
            const label n = multiRate.size();
            scalarList sums(n*(n + 1), Zero);  // a row by row, then b
            forAll(multiRate, r)
            {
                const DarcyWell& w = wells[multiRate[r]];
                forAll(w.cells, i)
                {
                    const label c = w.cells[i];
                    sums[n*n + r] += w.lambda[i]*p[c];
                    sums[n*r + r] += w.lambda[i];
                    forAll(multiRate, s)
                    {
                        sums[n*r + s] -= w.lambda[i]*response[s][c];
                    }
                }
            }
            sumAll(sums);
            List<scalarList> a(n, scalarList(n, Zero));
            scalarList b(n, Zero);
            forAll(multiRate, r)
            {
                b[r] = wells[multiRate[r]].value + sums[n*n + r];
                forAll(multiRate, s)
                {
                    a[r][s] = sums[n*r + s];
                }
            }
            const scalarList pw = solveDense(a, b);
            forAll(multiRate, s)
            {
                p.primitiveFieldRef() += pw[s]*response[s].primitiveField();
                wells[multiRate[s]].bhp = pw[s];
            }
            p.correctBoundaryConditions();
        }

        // check: well rates and the mass balance of the step
        // (local parts, one reduction for all wells: the flowing pressure of a
        // single-cell rate well comes from its one processor, rates are sums)
        scalarList part(wells.size(), Zero);
        forAll(wells, wi)
        {
            DarcyWell& w = wells[wi];
            if (w.rateControl && w.nCells == 1)
            {
                if (w.cells.size())
                {
                    part[wi] = p[w.cells[0]] + w.value/w.lambda[0];
                }
            }
            else
            {
                if (!w.rateControl)
                {
                    w.bhp = w.value;
                }
                forAll(w.cells, i)
                {
                    part[wi] += w.lambda[i]*(w.bhp - p[w.cells[i]]);
                }
            }
        }
        sumAll(part);
        scalar wellVolume = 0;
        forAll(wells, wi)
        {
            DarcyWell& w = wells[wi];
            if (w.rateControl && w.nCells == 1)
            {
                w.rate = w.value;
                w.bhp = part[wi];
            }
            else
            {
                w.rate = part[wi];
            }
            wellVolume += w.rate*dt;
            if (writer)
            {
                wellsCsv << runTime.value() << ',' << w.name << ','
                    << (w.rateControl ? "rate" : "bhp") << ',' << w.rate << ','
                    << w.bhp << '\n';
            }
            Info<< "    well " << w.name << ": rate " << w.rate << " m^3/s, bhp "
                << w.bhp << " Pa" << nl;
        }
        const scalar accumulation =
            gSum(storage.field()*V*(p.primitiveField() - p.oldTime().primitiveField()));
        const scalar scale = max(max(mag(accumulation), mag(wellVolume)), VSMALL);
        const scalar balance = mag(accumulation - wellVolume)/scale;
        if (writer)
        {
            balanceCsv << runTime.value() << ',' << accumulation << ',' << wellVolume
                << ',' << balance << '\n';
            wellsCsv.flush();
            balanceCsv.flush();
        }
        Info<< "    mass balance: accumulation " << accumulation << " m^3, wells "
            << wellVolume << " m^3, relative error " << balance << nl;

        runTime.write();
        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;
    return 0;
}
